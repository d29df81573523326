#!/usr/bin/python3
"""The viewer's page as a person uses it, in headless Chromium (Debian's chromium and
chromium-driver, driven by Selenium: python3-selenium). Two scenarios:

  live URL OUT   the simulated robot (tests/viewer_live.sh): the page shows the map, poses,
                 scan and channels; a click sends a goal the robot then drives to; keys drive
                 it; a SLAM mode switch and a set pose are confirmed by what comes back;
                 a channel that stops is marked silent; 10,000 particles arrive and draw
                 (frame rate and bus-to-page latency printed, not asserted: see eval viewer)
  log URL OUT    a course log (tests/viewer_log.sh): play, pause, seek and speed from the page
  mission URL OUT PID  a pallet task (tests/viewer_mission.sh) until process PID ends: the camera
                 with the tags drawn, the mission's states, the forks, the pallets

Screenshots (PNG) go to OUT. Exits 1 with the failed check's words."""
import json
import math
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "scripts"))
from headless_browser import FPS_JS, browser, wait_js  # noqa: E402
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys


def fail(msg):
    print(f"viewer_browser: FAIL: {msg}", flush=True)
    sys.exit(1)


def say(msg):
    print(f"viewer_browser: {msg}", flush=True)


def wait_for(d, js, what, timeout=30.0):
    v = wait_js(d, js, timeout)
    if not v:
        fail(f"{what} (waited {timeout:.0f} s for: {js})")
    return v


def state(d, expr):
    return d.execute_script("return " + expr + ";")


def click_world(d, x, y, shift=False, drag_to=None):
    """Clicks (or drags) the map canvas at world point (x, y)."""
    canvas = d.find_element(By.ID, "map")
    sx, sy = state(d, f"viewerView.toScreen({x}, {y})")
    w, h = state(d, "[document.getElementById('map').clientWidth, document.getElementById('map').clientHeight]")
    a = ActionChains(d).move_to_element_with_offset(canvas, int(sx - w / 2), int(sy - h / 2))
    if shift:
        a = a.key_down(Keys.SHIFT)
    if drag_to is None:
        a = a.click()
    else:
        ex, ey = state(d, f"viewerView.toScreen({drag_to[0]}, {drag_to[1]})")
        a = a.click_and_hold().move_by_offset(int(ex - sx), int(ey - sy)).release()
    if shift:
        a = a.key_up(Keys.SHIFT)
    a.perform()


FREE_GOAL_JS = """(() => {
  // a point 0.35-0.6 m from the robot whose surroundings (0.2 m) are free on the map
  const m = viewer.map, p = viewer.poses.SLAM_POSE;
  const free = (x, y) => {
    for (let dy = -0.2; dy <= 0.2; dy += m.resolution) for (let dx = -0.2; dx <= 0.2; dx += m.resolution) {
      const cx = Math.floor((x + dx - m.origin[0]) / m.resolution), cy = Math.floor((y + dy - m.origin[1]) / m.resolution);
      if (cx < 0 || cy < 0 || cx >= m.width || cy >= m.height || m.cells[cy * m.width + cx] >= -10) return false;
    }
    return true;
  };
  for (const r of [0.5, 0.4, 0.6, 0.35]) for (let k = 0; k < 16; ++k) {
    const a = k * Math.PI / 8, x = p.x + r * Math.cos(a), y = p.y + r * Math.sin(a);
    if (free(x, y)) return [x, y];
  }
  return null;
})()"""


def live(d, url, out):
    t0 = time.time()
    d.get(url)
    wait_for(d, "viewer.connected", "the page connects")
    wait_for(d, "viewer.map && viewer.map.cellsChanged > 0", "the SLAM map arrives")
    pixels = wait_for(d, "viewerView.mapPixels() > 2000 && viewerView.mapPixels()", "the map drawn on the canvas")
    wait_for(d, "viewer.poses.SLAM_POSE && viewer.poses.TRUE_POSE && viewer.scan", "poses and the scan")
    wait_for(d, "viewer.poses.SLAM_POSE.error_m !== undefined", "the SLAM pose's error")
    wait_for(d, "viewer.channels.find(c => c.name === 'LIDAR' && c.rate_hz > 5)", "LIDAR's rate")
    wait_for(d, "document.querySelector('#channels tr[data-channel=LIDAR]:not(.silent)')", "LIDAR's row in the table")
    names = state(d, "[...document.querySelectorAll('#channels tbody tr')].map(r => r.dataset.channel)")
    for ch in ("LIDAR", "ODOMETRY", "SLAM_MAP", "SLAM_POSE", "TRUE_POSE", "MBOT_IMU"):
        if ch not in names:
            fail(f"the channel table has no {ch} row: {names}")
    err = state(d, "viewer.poses.SLAM_POSE.error_m")
    if err > 0.1:
        fail(f"the SLAM pose error shown is {err:.3f} m at rest: the truth is not in the SLAM frame")
    updates = wait_for(d, "viewer.map.updates >= 3 && viewer.map.updates", "map changes after the first map")
    say(f"page live in {time.time() - t0:.1f} s: map {state(d, 'viewer.map.width')}x"
        f"{state(d, 'viewer.map.height')} ({pixels} canvas pixels drawn), "
        f"{updates} map messages, pose error {err * 1000:.0f} mm, "
        f"{len(names)} channels")
    d.save_screenshot(f"{out}/live_start.png")

    # a click on the map: a goal; the planner answers, the robot drives there. Zoomed in first
    # (as a person would with the wheel) so that a map cell is several pixels wide.
    d.execute_script("const p = viewer.poses.SLAM_POSE, v = viewerView.view;"
                     "v.auto = false; v.cx = p.x; v.cy = p.y; v.scale = 160;")
    goal = wait_for(d, FREE_GOAL_JS, "a free point near the robot on the map")
    click_world(d, goal[0], goal[1])
    wait_for(d, "viewer.acks.find(a => a.op === 'goal' && a.ok)", "the goal's acknowledgement")
    res = state(d, "viewer.map.resolution")
    sent = wait_for(d, "viewer.goal", "PATH_REQUEST back from the bus")
    off = math.hypot(sent["x"] - goal[0], sent["y"] - goal[1])
    if off > res:
        fail(f"PATH_REQUEST went out at ({sent['x']:.3f}, {sent['y']:.3f}), {off:.3f} m from the "
             f"clicked ({goal[0]:.3f}, {goal[1]:.3f}): more than one cell")
    start = state(d, "viewer.poses.TRUE_POSE")
    wait_for(d, "[...document.querySelectorAll('#acks li.confirmed')].some(li => li.textContent.includes('planner: a path'))",
             "the planner's answer confirmed on the page")
    target = wait_for(d, "viewer.controllerTarget", "the controller's target (CONTROLLER_TARGET)", 15)
    if math.hypot(target["x"] - goal[0], target["y"] - goal[1]) > 0.6:
        fail(f"the controller steers to ({target['x']:.2f}, {target['y']:.2f}), far from the goal")
    wait_for(d, f"Math.hypot(viewer.poses.SLAM_POSE.x - {goal[0]}, viewer.poses.SLAM_POSE.y - {goal[1]}) < 0.08",
             f"the robot reaches the clicked goal ({goal[0]:.2f}, {goal[1]:.2f})", timeout=60)
    p = state(d, "viewer.poses.SLAM_POSE")
    say(f"goal ({goal[0]:.3f}, {goal[1]:.3f}) clicked; PATH_REQUEST on the bus {off * 1000:.1f} mm "
        f"from it; the robot drove from ({start['x']:.2f}, {start['y']:.2f}) to ({p['x']:.2f}, {p['y']:.2f})")
    d.save_screenshot(f"{out}/live_goal.png")

    # the keyboard: hold the left arrow, the robot turns; release, it stops
    # the controller done with the path (no CONTROLLER_TARGET for 1.5 s: past its idle_command_s
    # of stop commands), so that the keys alone drive
    wait_for(d, "Date.now() - viewer.controllerTarget.seen > 1500", "the controller done with the path", 30)
    d.find_element(By.ID, "drive").click()
    theta0 = state(d, "viewer.poses.TRUE_POSE.theta")
    ActionChains(d).key_down(Keys.ARROW_LEFT).perform()
    wait_for(d, "viewer.command && viewer.command.w > 0.5", "the keyboard's turn command on MBOT_MOTOR_COMMAND", 5)
    time.sleep(1.5)
    ActionChains(d).key_up(Keys.ARROW_LEFT).perform()
    wait_for(d, "viewer.command && viewer.command.w === 0", "the stop after the key is released", 5)
    turned = abs(math.remainder(state(d, "viewer.poses.TRUE_POSE.theta") - theta0, 2 * math.pi))
    if turned < 0.5:
        fail(f"holding the left arrow for 1.5 s turned the robot by {turned:.2f} rad only")
    say(f"keyboard: turned {math.degrees(turned):.0f} deg in 1.5 s, stopped on release")
    d.find_element(By.ID, "drive").click()

    # a channel that stops is marked silent: PATH_REQUEST was sent once, seconds ago
    wait_for(d, "document.querySelector('#channels tr.silent[data-channel=PATH_REQUEST]')",
             "PATH_REQUEST marked silent", 10)
    if d.find_elements(By.CSS_SELECTOR, "#channels tr.silent[data-channel=LIDAR]"):
        fail("LIDAR is marked silent while it arrives")

    # SLAM into localization on its own map, then a pose set by dragging: both confirmed
    d.execute_script("document.getElementById('slam-mode').value = 'localization'")
    d.find_element(By.ID, "slam-mode-send").click()
    wait_for(d, "viewer.slam.mode === 'localization'", "SLAM's status in localization mode", 10)
    wait_for(d, "[...document.querySelectorAll('#acks li.confirmed')].some(li => li.textContent.includes('localization mode'))",
             "the mode switch confirmed on the page", 10)
    p = state(d, "viewer.poses.TRUE_POSE")
    q = state(d, "viewer.poses.SLAM_POSE")
    # the true pose (drawn in the SLAM frame), dragged toward its heading: where the robot is
    tx, ty, th = p["x"], p["y"], p["theta"]
    click_world(d, tx, ty, shift=True, drag_to=(tx + 0.3 * math.cos(th), ty + 0.3 * math.sin(th)))
    wait_for(d, "viewer.acks.find(a => a.op === 'set_pose' && a.ok)", "the set pose acknowledged")
    wait_for(d, "[...document.querySelectorAll('#acks li.confirmed')].some(li => li.textContent.includes('SLAM localizes at'))",
             "the set pose confirmed by SLAM_POSE", 15)
    q2 = state(d, "viewer.poses.SLAM_POSE")
    say(f"SLAM mode and pose set from the page: pose ({q['x']:.2f}, {q['y']:.2f}) -> "
        f"({q2['x']:.2f}, {q2['y']:.2f}), true ({tx:.2f}, {ty:.2f})")

    lat = sorted(state(d, "viewer.latency"))
    lat_p95 = lat[int(0.95 * (len(lat) - 1))]
    # 10,000 particles at 20 Hz (beside SLAM's own at 8 Hz): they arrive and frames keep coming
    p = state(d, "viewer.poses.SLAM_POSE")
    cloud = subprocess.Popen([os.path.join(os.environ["MBOT_BIN"], "mbot_send"), "--repeat", "200",
                              "particles", "10000", str(p["x"]), str(p["y"]), "0.3"])
    wait_for(d, "viewer.particleCount >= 10000", "10,000 particles arrive", 20)
    d.execute_script("viewer.latency = []")  # the latency under this load, apart
    fps = d.execute_async_script(FPS_JS, 3)
    d.save_screenshot(f"{out}/live_particles.png")
    cloud.kill()
    say(f"10,000 particles: {fps[0]:.0f} frames/s, longest frame {fps[1]:.0f} ms")
    # speed is measured here and written down (docs/viewer.md), not asserted: a loaded CI machine
    # is slower, not wrong (./mbot eval viewer checks the targets)
    errors = state(d, "viewer.errors || 0")
    if errors:
        fail(f"{errors} messages the page could not handle")
    flood = sorted(state(d, "viewer.latency"))
    p95 = flood[int(0.95 * (len(flood) - 1))]
    sent = state(d, "viewer.sentBytes")
    say(f"bus-to-page latency with 10,000 particles at 20 Hz: {len(flood)} messages, median "
        f"{flood[len(flood) // 2]} ms, p95 {p95} ms (before it: median {lat[len(lat) // 2]} ms, p95 "
        f"{lat_p95} ms); bytes to the page by kind: {sent}; {state(d, 'viewer.mapMessages')} map "
        f"messages, a whole map is {state(d, 'viewer.wholeMapBytes')} bytes")
    foxglove(d)


FOXGLOVE_JS = """
const done = arguments[arguments.length - 1];
// a small JSON Schema check: the types, the properties, array items and fixed lengths
function check(v, s, path, errs) {
  const t = s.type;
  if (t === 'object') {
    if (typeof v !== 'object' || v === null || Array.isArray(v)) return errs.push(path + ': not an object');
    for (const k in s.properties) { if (!(k in v)) errs.push(path + '.' + k + ': missing'); else check(v[k], s.properties[k], path + '.' + k, errs); }
    for (const k in v) if (!(k in s.properties)) errs.push(path + '.' + k + ': not in the schema');
  } else if (t === 'array') {
    if (!Array.isArray(v)) return errs.push(path + ': not an array');
    if (s.minItems !== undefined && v.length !== s.minItems) errs.push(path + ': ' + v.length + ' items, not ' + s.minItems);
    v.slice(0, 50).forEach((e, i) => check(e, s.items, path + '[' + i + ']', errs));
  } else if (t === 'integer') { if (!Number.isInteger(v)) errs.push(path + ': not an integer: ' + v); }
  else if (t === 'number') { if (typeof v !== 'number' && v !== null) errs.push(path + ': not a number'); }
  else if (t === 'string') { if (typeof v !== 'string') errs.push(path + ': not a string'); }
  else if (t === 'boolean') { if (typeof v !== 'boolean') errs.push(path + ': not a boolean'); }
}
const ws = new WebSocket(`ws://${location.host}/foxglove`, ['foxglove.websocket.v1']);
ws.binaryType = 'arraybuffer';
const r = { protocol: null, info: null, channels: {}, checked: {}, errors: {}, status: [] };
const byId = {}, schemas = {};
let nextSub = 1;
const finish = () => { ws.close(); done(r); };
const timer = setTimeout(finish, 8000);
ws.onopen = () => { r.protocol = ws.protocol; };
ws.onmessage = (e) => {
  if (typeof e.data === 'string') {
    const m = JSON.parse(e.data);
    if (m.op === 'serverInfo') r.info = m;
    if (m.op === 'status') r.status.push(m);
    if (m.op === 'advertise') for (const c of m.channels) {
      r.channels[c.topic] = { encoding: c.encoding, schemaEncoding: c.schemaEncoding, schemaName: c.schemaName };
      const sub = nextSub++;
      byId[sub] = c.topic; schemas[c.topic] = JSON.parse(c.schema);
      ws.send(JSON.stringify({ op: 'subscribe', subscriptions: [{ id: sub, channelId: c.id }] }));
    }
    return;
  }
  const v = new DataView(e.data);
  if (v.getUint8(0) !== 1) return;
  const topic = byId[v.getUint32(1, true)];
  if (!topic || topic in r.checked) return;
  const msg = JSON.parse(new TextDecoder().decode(new Uint8Array(e.data, 13)));
  const errs = [];
  check(msg, schemas[topic], topic, errs);
  r.checked[topic] = Number(v.getBigUint64(5, true));
  if (errs.length) r.errors[topic] = errs.slice(0, 5);
  if (topic === 'SLAM_POSE') r.pose = msg;
  if (Object.keys(r.checked).length === Object.keys(r.channels).length) { clearTimeout(timer); finish(); }
};"""


def foxglove(d):
    r = d.execute_async_script(FOXGLOVE_JS)
    if r["protocol"] != "foxglove.websocket.v1":
        fail(f"the Foxglove endpoint did not agree on the subprotocol: {r['protocol']!r}")
    if not r["info"] or "json" not in r["info"]["supportedEncodings"]:
        fail(f"no serverInfo with the json encoding: {r['info']}")
    for topic in ("SLAM_POSE", "LIDAR", "SLAM_MAP", "ODOMETRY", "TRUE_POSE"):
        c = r["channels"].get(topic)
        if not c or c["encoding"] != "json" or c["schemaEncoding"] != "jsonschema":
            fail(f"{topic} is not advertised as json with a jsonschema: {c}")
    if r["errors"]:
        fail(f"messages that do not match their schema: {r['errors']}")
    silent = sorted(set(r["channels"]) - set(r["checked"]))
    # channels that had one message long ago (PATH_REQUEST, FORKLIFT_COMMAND, ...) send nothing new
    regular = {"SLAM_POSE", "LIDAR", "SLAM_MAP", "ODOMETRY", "TRUE_POSE", "SLAM_PARTICLES",
               "SLAM_STATUS", "MBOT_IMU", "MBOT_ENCODERS"}
    if regular & set(silent):
        fail(f"no message within 8 s on {sorted(regular & set(silent))}")
    if not all(k in r["pose"] for k in ("utime", "x", "y", "theta")):
        fail(f"SLAM_POSE as JSON: {r['pose']}")
    say(f"Foxglove: {len(r['channels'])} channels advertised; a message of each of {len(r['checked'])} "
        f"checked against its schema ({', '.join(sorted(set(c['schemaName'] for c in r['channels'].values())))}); "
        f"not sent again in 8 s: {', '.join(silent) or 'none'}")


def log(d, url, out):
    d.get(url)
    wait_for(d, "viewer.connected && viewer.source !== 'live' && viewer.playback", "the log's playback state")
    wait_for(d, "viewer.poses.SLAM_POSE && viewer.poses.TRUE_POSE && viewer.scan", "the log's poses and scans")
    duration = state(d, "viewer.playback.duration_s")
    d.find_element(By.ID, "play").click()  # pause
    wait_for(d, "viewer.playback.playing === false", "pause")
    t_paused = state(d, "viewer.playback.t_s")
    time.sleep(1.0)
    if abs(state(d, "viewer.playback.t_s") - t_paused) > 0.05:
        fail("the log went on while paused")
    # seek forwards to 3/4 and back to 1/4 with the slider
    for frac in (0.75, 0.25):
        target = round(duration * frac, 1)
        d.execute_script(f"const s = document.getElementById('seek'); s.value = {target};"
                         "s.dispatchEvent(new Event('change'))")
        wait_for(d, f"Math.abs(viewer.playback.t_s - {target}) < 0.2", f"the seek to {target} s")
        wait_for(d, "viewer.map && viewer.poses.SLAM_POSE", f"the map and pose at {target} s")
        say(f"seek to {target:.1f} s: map {state(d, 'viewer.map.width')}x{state(d, 'viewer.map.height')}, "
            f"SLAM pose ({state(d, 'viewer.poses.SLAM_POSE.x'):.2f}, {state(d, 'viewer.poses.SLAM_POSE.y'):.2f})")
    d.save_screenshot(f"{out}/log_seek.png")
    d.execute_script("const s = document.getElementById('speed'); s.value = '5'; s.dispatchEvent(new Event('change'))")
    wait_for(d, "viewer.playback.speed === 5", "the speed change")
    d.find_element(By.ID, "play").click()
    t1 = state(d, "viewer.playback.t_s")
    time.sleep(1.0)
    advanced = state(d, "viewer.playback.t_s") - t1
    if not 3.0 < advanced < 7.0:
        fail(f"at 5x the log advanced {advanced:.1f} s in 1 s of wall time")
    # actions are refused while a log plays: nothing is sent to a robot
    click_world(d, 0.0, 0.0)
    wait_for(d, "viewer.acks.find(a => a.op === 'goal' && !a.ok)", "the goal refused during playback")
    say(f"log of {duration:.1f} s: pause, seek both ways, 5x ({advanced:.1f} s in 1 s), goals refused")


def pause_and_resume(d):
    """The page's mission stop and start buttons: the robot stands still while paused."""
    d.find_element(By.CSS_SELECTOR, "[data-mission=pause]").click()
    wait_for(d, "viewer.mission.paused === true", "MISSION_STATUS paused after the stop button", 20)
    time.sleep(0.5)  # the last command before the pause wears off
    p0 = d.execute_script("return viewer.poses.TRUE_POSE")
    time.sleep(2.0)
    p1 = d.execute_script("return viewer.poses.TRUE_POSE")
    moved = math.hypot(p1["x"] - p0["x"], p1["y"] - p0["y"])
    if moved > 0.01:
        fail(f"the robot moved {moved:.3f} m while the mission was paused")
    d.find_element(By.CSS_SELECTOR, "[data-mission=resume]").click()
    wait_for(d, "viewer.mission.paused === false", "MISSION_STATUS running after the start button", 20)
    wait_for(d, "[...document.querySelectorAll('#acks li.confirmed')].filter(li => li.textContent.includes('the mission')).length >= 2",
             "the stop and the start confirmed on the page", 10)
    say(f"mission stopped from the page: the robot moved {moved * 1000:.1f} mm in 2 s; started again")


def mission(d, url, out, launcher_pid):
    """Watches a pallet task until its launcher exits: what the page showed, at its best."""
    d.get(url)
    wait_for(d, "viewer.connected", "the page connects")
    seen = {"states": [], "images": 0, "tag_frames": 0, "fork_mm": 0.0, "pallets_known": 0,
            "true_pallets": 0}
    shot = paused_once = False
    while os.path.exists(f"/proc/{launcher_pid}"):
        s = d.execute_script("""return {state: viewer.mission && viewer.mission.state,
            images: viewer.imageFrames || 0, tags: viewer.tagFramesDrawn || 0,
            fork: viewer.forklift ? viewer.forklift.height_mm : 0,
            known: viewer.mission ? viewer.mission.pallets.length : 0,
            truth: viewer.truePallets ? viewer.truePallets.pallets.length : 0}""")
        if s["state"] and (not seen["states"] or seen["states"][-1] != s["state"]):
            seen["states"].append(s["state"])
        seen["images"], seen["tag_frames"] = s["images"], s["tags"]
        seen["fork_mm"] = max(seen["fork_mm"], s["fork"])
        seen["pallets_known"] = max(seen["pallets_known"], s["known"])
        seen["true_pallets"] = max(seen["true_pallets"], s["truth"])
        if s["state"] == "approach" and not paused_once:
            pause_and_resume(d)
            paused_once = True
        if s["tags"] > 0 and not shot:
            d.save_screenshot(f"{out}/mission_tags.png")
            d.find_element(By.ID, "camera").screenshot(f"{out}/camera_tags.png")
            shot = True
        time.sleep(0.5)
    say(f"mission: states {' > '.join(seen['states'])}; {seen['images']} camera frames, "
        f"{seen['tag_frames']} with the detector's tags drawn; forks up to {seen['fork_mm']:.0f} mm; "
        f"{seen['pallets_known']} pallet known, {seen['true_pallets']} true")
    if not paused_once:
        fail("the mission never reached approach: the pause was not tried")
    zones = d.execute_script("return viewer.mission ? viewer.mission.zones : []")
    if not zones:
        fail("no drop zone shown (MISSION_STATUS' zones)")
    for state in ("localize", "approach", "pick", "carry"):
        if state not in seen["states"]:
            fail(f"the page never showed the mission in {state}")
    if seen["tag_frames"] < 1:
        fail("no camera frame with the detector's tags drawn on it")
    if seen["fork_mm"] < 20:
        fail(f"the forks shown never rose (at most {seen['fork_mm']:.0f} mm)")
    if seen["pallets_known"] < 1 or seen["true_pallets"] < 1:
        fail("the pallets (known, true) were not shown")


def main():
    if len(sys.argv) == 5 and sys.argv[1] == "mission":
        d = browser()
        try:
            mission(d, sys.argv[2], sys.argv[3], int(sys.argv[4]))
        except (SystemExit, Exception):
            d.save_screenshot(f"{sys.argv[3]}/failed.png")
            raise
        finally:
            d.quit()
        say("PASS")
        return 0
    if len(sys.argv) != 4 or sys.argv[1] not in ("live", "log"):
        print(__doc__)
        return 2
    what, url, out = sys.argv[1:]
    d = browser()
    try:
        (live if what == "live" else log)(d, url, out)
    except (SystemExit, Exception):
        d.save_screenshot(f"{out}/failed.png")
        for e in d.get_log("browser")[-20:]:
            print("browser:", json.dumps(e))
        raise
    finally:
        d.quit()
    say("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
