#!/usr/bin/env bash
# ./mbot detect-tags on the AprilTag library's real photos: the JSON contract (images, tags with
# id, corners, R, t, reprojection_px, decision_margin), every tag of the reference lists found,
# and an unreadable image reported and skipped with exit code 1. The detector set as the library's
# own test made the lists: no edge refinement, 2 bit errors corrected (apriltag_detector_add_family);
# one tag of 34085369442 is found only with 2 bit errors once the photo is decoded by libjpeg-turbo.
set -euo pipefail
BIN="$1"; OUT="$2"; SHARED="$3"
rm -rf "$OUT"; mkdir -p "$OUT"
P="$SHARED/data/apriltag/photos_apriltag36h11"
"$BIN/detect_tags" "$P"/*.jpg --family tag36h11 --tag-size 0.1 --intrinsics 600,600,400,266 \
  --no-refine-edges --max-hamming 2 --json "$OUT/tags.json" > "$OUT/out.txt"
python3 - "$OUT/tags.json" "$P" <<'Q'
import json, sys, glob, os
d = json.load(open(sys.argv[1]))
imgs = {os.path.basename(i["file"]): i for i in d["images"]}
assert len(imgs) == 4, imgs.keys()
for ref in glob.glob(sys.argv[2] + "/*.txt"):
    name = os.path.basename(ref)[:-4] + ".jpg"
    n = sum(1 for l in open(ref) if l.strip())
    tags = imgs[name]["tags"]
    assert len(tags) == n, (name, len(tags), n)
    for t in tags:
        for k in ("id", "corners", "R", "t", "reprojection_px", "decision_margin"):
            assert k in t, k
        assert len(t["corners"]) == 4 and len(t["R"]) == 3 and len(t["t"]) == 3 and t["t"][2] > 0
assert [t["id"] for t in imgs["tag1_640_480.jpg"]["tags"]] == [1]
print("detect-tags: all", sum(len(i["tags"]) for i in d["images"]), "tags of the reference lists found")
Q
printf 'not an image' > "$OUT/corrupt.png"
set +e
"$BIN/detect_tags" "$OUT/corrupt.png" "$P/tag1_640_480.jpg" --family tag36h11 > "$OUT/bad.txt" 2> "$OUT/bad.err"
rc=$?
set -e
[[ $rc == 1 ]] || { echo "exit code $rc for a corrupt image"; exit 1; }
grep -q "corrupt.png: cannot read it as an image" "$OUT/bad.err"
grep -q "tag1_640_480.jpg: 1 tag" "$OUT/bad.txt"
"$BIN/detect_tags" "$P/tag1_640_480.jpg" --family tag99h1 2> "$OUT/fam.err" && exit 1
grep -q "unknown tag family 'tag99h1'" "$OUT/fam.err"
echo "detect_tags: ok"
