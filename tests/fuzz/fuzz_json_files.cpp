// SPDX-License-Identifier: Apache-2.0
// The JSON formats: a pipeline graph (and its frame plans), a camera and a camera pair, a weights
// file, an expression space and a landmarks file, all from the same bytes.
#include "io/camera_file.h"
#include "io/examples_file.h"
#include "io/landmarks_file.h"
#include "io/pipeline_graph.h"
#include "io/weights_file.h"
#include "pipeline/frame_plan.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace crease;
  namespace fs = std::filesystem;
  fuzz::read_as_file(data, size, "graph.json", [](const fs::path& p) {
    const PipelineGraph graph = read_pipeline_graph(p);
    (void)plan_frames(graph, {1, 2}, false);
  });
  fuzz::read_as_file(data, size, "camera.json", [](const fs::path& p) { read_camera_file(p); });
  fuzz::read_as_file(data, size, "pair.json", [](const fs::path& p) { read_camera_pair_file(p); });
  fuzz::read_as_file(data, size, "weights.json", [](const fs::path& p) {
    read_weights_file(p, {"neutral", "smile", "frown"});
  });
  fuzz::read_as_file(data, size, "EXAMPLES.json", [](const fs::path& p) { read_examples_file(p); });
  fuzz::read_as_file(data, size, "landmarks.json",
                     [](const fs::path& p) { read_landmarks_file(p, 100, {}); });
  return 0;
}
