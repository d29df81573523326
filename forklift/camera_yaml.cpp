// The camera calibration reader (load_intrinsics). The YAML is parsed by libyaml's document
// loader, a small C parser that builds the node tree without recursion and has long been fuzzed,
// instead of OpenCV's FileStorage, in which our fuzzer found a hang, a std::length_error and an
// allocation of whatever size a matrix header claims (docs/reliability.md). It reads OpenCV's
// own files (a "%YAML:1.0" first line, !!opencv-matrix nodes, as save_intrinsics writes them)
// and ROS camera_calibration's (the same keys, plain maps).
#include <yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/text_lines.hpp"
#include "forklift/tag_detector.hpp"

namespace mbot::forklift {
namespace {

constexpr size_t kMaxFileBytes = 1 << 20;  // a calibration is a few hundred bytes

/// One parsed YAML document; every lookup returns nullptr or nothing when absent or mistyped.
class YamlDocument {
 public:
  YamlDocument(const std::string& text, const std::string& path) {
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser)) throw std::runtime_error(path + ": out of memory");
    yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text.data()),
                                 text.size());
    const bool ok = yaml_parser_load(&parser, &doc_) != 0;
    std::string problem;
    if (!ok) {
      problem = std::string(parser.problem ? parser.problem : "not YAML") + " at line " +
                std::to_string(parser.problem_mark.line + 1);
    }
    yaml_parser_delete(&parser);
    if (!ok) throw std::runtime_error(path + ": not a camera calibration YAML (" + problem + ")");
  }
  ~YamlDocument() { yaml_document_delete(&doc_); }
  YamlDocument(const YamlDocument&) = delete;
  YamlDocument& operator=(const YamlDocument&) = delete;

  const yaml_node_t* root() { return yaml_document_get_root_node(&doc_); }

  /// The value of `key` in a mapping node (the first, if the key repeats).
  const yaml_node_t* get(const yaml_node_t* map, const std::string& key) {
    if (!map || map->type != YAML_MAPPING_NODE) return nullptr;
    for (auto* p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
      if (scalar(node(p->key)) == key) return node(p->value);
    }
    return nullptr;
  }

  static std::optional<std::string> scalar(const yaml_node_t* n) {
    if (!n || n->type != YAML_SCALAR_NODE) return std::nullopt;
    return std::string(reinterpret_cast<const char*>(n->data.scalar.value), n->data.scalar.length);
  }

  std::vector<const yaml_node_t*> items(const yaml_node_t* seq) {
    std::vector<const yaml_node_t*> out;
    if (!seq || seq->type != YAML_SEQUENCE_NODE) return out;
    for (auto* i = seq->data.sequence.items.start; i < seq->data.sequence.items.top; ++i)
      out.push_back(node(*i));
    return out;
  }

 private:
  const yaml_node_t* node(int id) { return yaml_document_get_node(&doc_, id); }
  yaml_document_t doc_{};
};

std::optional<double> number(const yaml_node_t* n) {
  const auto s = YamlDocument::scalar(n);
  if (!s || s->empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s->c_str(), &end);
  if (end != s->c_str() + s->size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// A matrix node (OpenCV's {rows, cols, dt, data} or ROS's {rows, cols, data}) as its values in
/// row-major order, its rows x cols checked against its data; empty when the key is absent.
std::vector<double> matrix(YamlDocument& doc, const std::string& key, size_t max_values,
                           int rows_wanted, int cols_wanted, const std::string& path) {
  const yaml_node_t* n = doc.get(doc.root(), key);
  if (!n) return {};
  const auto rows = number(doc.get(n, "rows")), cols = number(doc.get(n, "cols"));
  const auto data = doc.items(doc.get(n, "data"));
  const std::string what = path + ": " + key;
  if (!rows || !cols || *rows < 1 || *cols < 1 || *rows * *cols > static_cast<double>(max_values) ||
      data.size() != static_cast<size_t>(*rows * *cols) ||
      (rows_wanted > 0 && (*rows != rows_wanted || *cols != cols_wanted))) {
    throw std::runtime_error(
        what + ": not a " +
        (rows_wanted > 0
             ? std::to_string(rows_wanted) + "x" + std::to_string(cols_wanted) + " matrix"
             : "matrix of at most " + std::to_string(max_values) + " values") +
        " (rows, cols and as many values in data)");
  }
  std::vector<double> v;
  for (const auto* item : data) {
    const auto x = number(item);
    if (!x) throw std::runtime_error(what + ": a value in data is not a finite number");
    v.push_back(*x);
  }
  return v;
}

int image_size(YamlDocument& doc, const std::string& key, const std::string& path) {
  const yaml_node_t* n = doc.get(doc.root(), key);
  if (!n) return 0;  // not given
  const auto v = number(n);
  if (!v || *v < 0 || *v > 100000 || *v != std::floor(*v))
    throw std::runtime_error(path + ": " + key + " is not a whole number in 0..100000");
  return static_cast<int>(*v);
}

std::string read_text(const std::string& path) {
  std::string text = read_small_file(path, kMaxFileBytes, "a camera calibration");
  // OpenCV's first line, "%YAML:1.0", is not a YAML 1.1 directive: dropped, as OpenCV does.
  if (text.rfind("%YAML", 0) == 0) {
    const auto eol = text.find('\n');
    text.erase(0, eol == std::string::npos ? text.size() : eol + 1);
  }
  return text;
}

}  // namespace

Intrinsics load_intrinsics(const std::string& path) {
  if (!std::filesystem::exists(path))
    throw std::runtime_error(path + ": no camera calibration file");
  YamlDocument doc(read_text(path), path);
  if (!doc.root() || doc.root()->type != YAML_MAPPING_NODE)
    throw std::runtime_error(path + ": not a camera calibration YAML (not a map of keys)");
  const auto K = matrix(doc, "camera_matrix", 9, 3, 3, path);
  if (K.empty()) throw std::runtime_error(path + ": camera_matrix missing");
  Intrinsics k;
  k.fx = K[0], k.fy = K[4], k.cx = K[2], k.cy = K[5];
  if (!k.valid()) throw std::runtime_error(path + ": camera_matrix has fx or fy <= 0");
  k.distortion = matrix(doc, "distortion_coefficients", 14, 0, 0, path);
  k.width = image_size(doc, "image_width", path);
  k.height = image_size(doc, "image_height", path);
  return k;
}

}  // namespace mbot::forklift
