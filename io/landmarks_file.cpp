// SPDX-License-Identifier: Apache-2.0
#include "io/landmarks_file.h"

#include <cmath>
#include <map>

#include <fmt/format.h>

#include "io/json_file.h"
#include "nodes/error.h"

namespace crease {

std::vector<Landmark> read_landmarks_file(const std::filesystem::path& path, int vertex_count,
                                          const std::string& mesh) {
  const nlohmann::json document = read_json_file(path);
  const JsonValue root(path, document, "");
  if (!document.is_object()) root.fail("expected an object {\"marker_name\": vertex_index, ...}");
  if (document.empty()) root.fail("names no landmarks; the fit needs at least 4");
  std::vector<Landmark> landmarks;
  std::map<int, std::string> owner;
  for (const auto& [name, value] : document.items()) {
    const JsonValue index = root[name];
    const double v = index.number();
    if (v < 0 || v != std::floor(v))
      index.fail(fmt::format("expected a vertex index (a whole number ≥ 0), got {}", v));
    if (v >= vertex_count)
      index.fail(fmt::format("vertex {} is out of range: {} has {} vertices (0 to {})", v, mesh,
                             vertex_count, vertex_count - 1));
    auto [it, inserted] = owner.emplace(int(v), name);
    if (!inserted)
      index.fail(
          fmt::format("vertex {} is also the landmark \"{}\"; one vertex cannot sit on two "
                      "markers",
                      v, it->second));
    landmarks.push_back({name, int(v)});
  }
  return landmarks;
}

void write_landmarks_file(AtomicOutput& out, const std::vector<Landmark>& landmarks) {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  for (const Landmark& l : landmarks) {
    if (l.name.empty() || json.contains(l.name) || l.vertex < 0)
      throw_processing(
          fmt::format("{}: landmark \"{}\" (vertex {}) cannot be written: names "
                      "must be non-empty and distinct, vertices ≥ 0",
                      out.target().string(), l.name, l.vertex));
    json[l.name] = l.vertex;
  }
  write_json_text(out.temporary(), out.target().filename().string(), json);
  out.commit();
}

}  // namespace crease
