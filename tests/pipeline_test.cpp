// SPDX-License-Identifier: Apache-2.0
// Pipeline graphs and the farm's engine-neutral part, without running anything: GRAPH.json's
// structure, the per-frame plan (order, cycles, missing inputs, frame tokens, what is skipped),
// cutting a frame set into tasks, and each engine's job files, with the Slurm script's retry cap
// run by bash against a stand-in scontrol.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include "io/frame_set.h"
#include "io/pipeline_graph.h"
#include "nodes/error.h"
#include "pipeline/deadline_job.h"
#include "pipeline/farm_job.h"
#include "pipeline/frame_chunks.h"
#include "pipeline/frame_plan.h"
#include "pipeline/opencue_job.h"
#include "pipeline/slurm_job.h"
#include "tests/cli_run.h"
#include "tests/expect_error.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::expect_bad_input;
using test::TempDir;
using test::write_text;

/// An empty file: the plan only asks whether files exist.
fs::path touch(const fs::path& path) {
  return write_text(path, "");
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A step as GRAPH.json writes it: convert INPUT -o OUTPUT.
std::string convert_step(const std::string& name, const std::string& input,
                         const std::string& output) {
  return fmt::format(
      R"({{"name": "{}", "op": "convert", "inputs": {{"input": "{}"}}, "outputs": {{"output": "{}"}}}})",
      name, input, output);
}

PipelineGraph graph_of(const TempDir& dir, const std::vector<std::string>& steps) {
  std::string json = "{\"steps\": [";
  for (std::size_t i = 0; i < steps.size(); ++i) json += (i ? ", " : "") + steps[i];
  return read_pipeline_graph(write_text(dir / "graph.json", json + "]}"));
}

/// The step names of a frame's plan, in its order.
std::vector<std::string> order_of(const PipelineGraph& graph, const FramePlan& plan) {
  std::vector<std::string> names;
  for (const PlannedStep& s : plan.steps) names.push_back(graph.steps[s.step].name);
  return names;
}

std::vector<bool> runs_of(const FramePlan& plan) {
  std::vector<bool> runs;
  for (const PlannedStep& s : plan.steps) runs.push_back(s.run);
  return runs;
}

// ---------------------------------------------------------------------------------------------
// GRAPH.json

TEST(PipelineGraph, ReadsStepsArgumentsAndParameters) {
  TempDir dir;
  const PipelineGraph graph = read_pipeline_graph(write_text(dir / "g.json", R"({"steps": [
    {"name": "dots", "op": "markers  detect", "inputs": {"image": "plate.####.exr",
     "layout": "/abs/layout.csv"}, "outputs": {"-o": "m.####.csv"},
     "params": {"threshold": 0.25, "min-area": 12, "gate": 1e-7, "color": "0,1,0",
                "similarity": true, "quiet": false, "aov": ["albedo", 3]}},
    {"name": "ps", "op": "sfs", "inputs": {"images": ["a.exr", "b.exr", "c.exr"]},
     "outputs": {"output": "n.exr"}}]})"));
  ASSERT_EQ(graph.steps.size(), 2u);
  const PipelineStep& dots = graph.steps[0];
  EXPECT_EQ(dots.name, "dots");
  EXPECT_EQ(dots.op, (std::vector<std::string>{"markers", "detect"}));
  EXPECT_EQ(dots.label(), "dots (markers detect)");
  EXPECT_EQ(dots.where, "steps[0]");
  ASSERT_EQ(dots.inputs.size(), 2u);
  EXPECT_EQ(dots.outputs[0].key, "-o");
  EXPECT_EQ(dots.outputs[0].where, "steps[0].outputs.-o");
  // Numbers read back as the very numbers (integers as integers); false drops the flag.
  std::map<std::string, StepArgument> params;
  for (const StepArgument& p : dots.parameters) params[p.key] = p;
  EXPECT_EQ(params.size(), 6u);
  EXPECT_FALSE(params.count("quiet"));
  EXPECT_EQ(params["threshold"].values, std::vector<std::string>{"0.25"});
  EXPECT_EQ(params["min-area"].values, std::vector<std::string>{"12"});
  EXPECT_EQ(std::stod(params["gate"].values[0]), 1e-7);
  EXPECT_TRUE(params["similarity"].flag);
  EXPECT_TRUE(params["similarity"].values.empty());
  EXPECT_EQ(params["aov"].values, (std::vector<std::string>{"albedo", "3"}));
  EXPECT_EQ(graph.steps[1].inputs[0].values, (std::vector<std::string>{"a.exr", "b.exr", "c.exr"}));
  // Relative paths are the graph folder's; absolute ones stay.
  EXPECT_EQ(graph.resolve("plate.0001.exr"), fs::absolute(dir / "plate.0001.exr"));
  EXPECT_EQ(graph.resolve("/abs/layout.csv"), fs::path("/abs/layout.csv"));
}

TEST(PipelineGraph, BadStructureIsBadInputNamingTheFileAndPlace) {
  TempDir dir;
  auto expect_bad = [&](const std::string& json, std::initializer_list<std::string> needles) {
    const fs::path file = write_text(dir / "g.json", json);
    expect_bad_input([&] { read_pipeline_graph(file); }, needles);
  };
  const std::string ok = convert_step("a", "in.exr", "out.exr");
  expect_bad(R"({"steps": [)" + ok + R"(], "frame": 3})", {"g.json", "frame"});
  expect_bad(R"({"steps": []})", {"g.json", "steps", "at least 1"});
  expect_bad(R"({"steps": [)" + ok + ", " + ok + "]}", {"g.json", "steps[1].name", "unique"});
  expect_bad(R"({"steps": [{"name": "a b", "op": "convert", "outputs": {"output": "x"}}]})",
             {"steps[0].name", "a b"});
  expect_bad(R"({"steps": [{"name": "a", "op": "convert", "inputs": {"input": "x"}}]})",
             {"steps[0]", "no outputs"});
  expect_bad(R"({"steps": [{"name": "a", "op": "convert", "outputs": ["x"]}]})",
             {"steps[0].outputs", "object"});
  expect_bad(R"({"steps": [{"name": "a", "op": " ", "outputs": {"o": "x"}}]})", {"steps[0].op"});
  expect_bad(R"({"steps": [{"name": "a", "op": "convert", "outputs": {"o": "x"}, "when": 1}]})",
             {"steps[0]", "when"});
  expect_bad(R"({"steps": [{"name": "a", "op": "convert", "outputs": {"o": 3}}]})",
             {"steps[0].outputs.o", "file name"});
  expect_bad(R"({"steps": [{"name": "a", "op": "convert", "outputs": {"o": "x"},
                 "params": {"p": {"x": 1}}}]})",
             {"steps[0].params.p"});
  expect_bad(R"({"steps": )", {"g.json:1"});
}

// ---------------------------------------------------------------------------------------------
// The plan

TEST(FramePlan, StepsComeAfterTheStepsTheyReadFrom) {
  TempDir dir;
  touch(dir / "plate.0007.exr");
  // Listed readers first; b reads a's output through another spelling of the same token.
  const PipelineGraph graph = graph_of(dir, {convert_step("c", "b.####.exr", "c.####.exr"),
                                             convert_step("b", "work/../a.%04d.exr", "b.####.exr"),
                                             convert_step("free", "plate.####.exr", "free.$F4.exr"),
                                             convert_step("a", "plate.####.exr", "a.####.exr")});
  const std::vector<FramePlan> plans = plan_frames(graph, {7}, false);
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0].frame, 7);
  // Where dependencies allow, the graph's order: free (index 2) is ready before a (index 3).
  EXPECT_EQ(order_of(graph, plans[0]), (std::vector<std::string>{"free", "a", "b", "c"}));
  EXPECT_TRUE(plans[0].steps[0].after.empty());
  EXPECT_EQ(plans[0].steps[2].after, std::vector<std::size_t>{1});  // b after a
  EXPECT_EQ(plans[0].steps[3].after, std::vector<std::size_t>{2});  // c after b
  EXPECT_EQ(plans[0].steps[3].files.outputs[0][0], fs::absolute(dir / "c.0007.exr"));
  EXPECT_EQ(plans[0].steps[0].files.outputs[0][0], fs::absolute(dir / "free.0007.exr"));
}

TEST(FramePlan, CycleIsBadInputListingItsSteps) {
  TempDir dir;
  touch(dir / "plate.0001.exr");
  const PipelineGraph graph = graph_of(dir, {convert_step("head", "plate.####.exr", "h.####.exr"),
                                             convert_step("x", "y.####.exr", "x.####.exr"),
                                             convert_step("y", "x.####.exr", "y.####.exr")});
  expect_bad_input([&] { plan_frames(graph, {1}, false); },
                   {"graph.json", "cycle", "y (convert) -> x (convert) -> y (convert)"});
}

TEST(FramePlan, StepReadingItsOwnOutputIsBadInput) {
  TempDir dir;
  const PipelineGraph graph = graph_of(dir, {convert_step("a", "a.####.exr", "a.####.exr")});
  expect_bad_input([&] { plan_frames(graph, {1}, false); },
                   {"graph.json", "steps[0].inputs.input", "writes itself"});
}

TEST(FramePlan, TwoWritersOfOneFileAreBadInput) {
  TempDir dir;
  touch(dir / "p.0001.exr");
  const PipelineGraph graph = graph_of(dir, {convert_step("a", "p.####.exr", "o.####.exr"),
                                             convert_step("b", "p.####.exr", "o.@@@@.exr")});
  expect_bad_input(
      [&] { plan_frames(graph, {1}, false); },
      {"graph.json", "steps[1].outputs.output", "steps[0].outputs.output", "o.0001.exr"});
}

TEST(FramePlan, InputNoStepWritesMustExist) {
  TempDir dir;
  const PipelineGraph graph = graph_of(dir, {convert_step("a", "plate.####.exr", "a.####.exr"),
                                             convert_step("b", "a.####.exr", "b.####.exr")});
  touch(dir / "plate.0001.exr");
  expect_bad_input(
      [&] {
        plan_frames(graph, {1, 2}, false);
      },
      {"graph.json", "steps[0].inputs.input", "plate.####.exr", "frame 2", "plate.0002.exr"});
  touch(dir / "plate.0002.exr");
  EXPECT_EQ(plan_frames(graph, {1, 2}, false).size(), 2u);  // a.####.exr is a's output
}

TEST(FramePlan, MultiFrameOutputsNeedAFrameToken) {
  TempDir dir;
  touch(dir / "still.exr");
  const PipelineGraph graph = graph_of(dir, {convert_step("a", "still.exr", "out.exr")});
  expect_bad_input(
      [&] {
        plan_frames(graph, {1, 2}, false);
      },
      {"graph.json", "steps[0].outputs.output", "out.exr", "no frame token", "2 frames"});
  EXPECT_EQ(plan_frames(graph, {5}, false).size(), 1u);  // one frame: one file is right
}

TEST(FramePlan, StepsRunWhenAnOutputIsMissingOrWhatTheyReadIsRemade) {
  TempDir dir;
  touch(dir / "plate.0001.exr");
  const PipelineGraph graph = graph_of(dir, {convert_step("a", "plate.####.exr", "a.####.exr"),
                                             convert_step("b", "a.####.exr", "b.####.exr")});
  auto runs = [&](bool force) { return runs_of(plan_frames(graph, {1}, force)[0]); };
  EXPECT_EQ(runs(false), (std::vector<bool>{true, true}));  // nothing exists
  touch(dir / "a.0001.exr");
  EXPECT_EQ(runs(false), (std::vector<bool>{false, true}));  // b's output is missing
  touch(dir / "b.0001.exr");
  EXPECT_EQ(runs(false), (std::vector<bool>{false, false}));  // all there: nothing to do
  EXPECT_TRUE(frame_complete(graph, 1));
  EXPECT_EQ(runs(true), (std::vector<bool>{true, true}));  // --force
  fs::remove(dir / "a.0001.exr");
  EXPECT_FALSE(frame_complete(graph, 1));
  EXPECT_EQ(runs(false), (std::vector<bool>{true, true}));  // a is remade, so b is too
}

TEST(FramePlan, SkippedStepsNeedNoInputs) {
  TempDir dir;
  const PipelineGraph graph = graph_of(dir, {convert_step("a", "plate.####.exr", "a.####.exr")});
  touch(dir / "a.0003.exr");  // done before the plate was archived
  EXPECT_EQ(runs_of(plan_frames(graph, {3}, false)[0]), std::vector<bool>{false});
  expect_bad_input([&] { plan_frames(graph, {3}, true); }, {"plate.####.exr", "frame 3"});
}

// ---------------------------------------------------------------------------------------------
// Frame sets into tasks

std::vector<std::vector<int>> sample_sets() {
  std::vector<std::vector<int>> sets = {parse_frame_set("1-20"), parse_frame_set("1001-1100x3"),
                                        parse_frame_set("1,5,10-20"), parse_frame_set("-10--1"),
                                        parse_frame_set("42")};
  std::mt19937 random(8);
  for (int n = 0; n < 20; ++n) {  // random subsets of -50..150
    std::vector<int> set;
    for (int f = -50; f <= 150; ++f)
      if (random() % 3 == 0) set.push_back(f);
    if (!set.empty()) sets.push_back(set);
  }
  return sets;
}

TEST(FrameChunks, ChunksCoverTheSetInOrderEachFrameOnce) {
  for (const std::vector<int>& frames : sample_sets())
    for (int chunk : {1, 2, 3, 5, 7, 64, 200}) {
      const std::size_t count = chunk_count(frames.size(), chunk);
      EXPECT_EQ(count, (frames.size() + chunk - 1) / chunk);
      std::vector<int> joined;
      for (std::size_t i = 0; i < count; ++i) {
        const std::vector<int> part = chunk_frames(frames, chunk, long(i));
        EXPECT_EQ(part.size(), i + 1 < count ? std::size_t(chunk)
                                             : frames.size() - (count - 1) * std::size_t(chunk));
        // An engine naming a task by its first and last frame gets exactly the chunk back.
        EXPECT_EQ(frames_between(frames, part.front(), part.back()), part);
        joined.insert(joined.end(), part.begin(), part.end());
      }
      EXPECT_EQ(joined, frames) << "chunk " << chunk;
    }
}

TEST(FrameChunks, TaskOutsideTheJobIsBadInput) {
  const std::vector<int> frames = parse_frame_set("1-20");
  expect_bad_input([&] { chunk_frames(frames, 5, 4); }, {"--task 4", "4 tasks", "0 to 3"});
  expect_bad_input([&] { chunk_frames(frames, 5, -1); }, {"--task -1"});
  expect_bad_input([&] { chunk_frames(frames, 0, 0); }, {"--chunk 0"});
  expect_bad_input([&] { frames_between(frames, 30, 40); }, {"--first 30", "--last 40"});
}

TEST(FrameChunks, FrameSetTextReadsBackToTheSameFrames) {
  EXPECT_EQ(frame_set_text(parse_frame_set("1-20")), "1-20");
  EXPECT_EQ(frame_set_text({1, 3, 5, 7}), "1-7x2");
  EXPECT_EQ(frame_set_text({1, 5}), "1,5");
  EXPECT_EQ(frame_set_text({-3, -2, -1}), "-3--1");
  EXPECT_EQ(frame_set_text({1, 2, 3, 10, 20, 30, 31}), "1-3,10-30x10,31");
  EXPECT_EQ(frame_set_text({42}), "42");
  for (const std::vector<int>& frames : sample_sets())
    EXPECT_EQ(parse_frame_set(frame_set_text(frames)), frames) << frame_set_text(frames);
}

// ---------------------------------------------------------------------------------------------
// Engines

FarmJob sample_job(const TempDir& dir) {
  FarmJob job;
  job.name = "crease-shot";
  job.executable = dir / "bin/fake-crease";
  job.graph = dir / "shot & co/graph.json";
  job.frames = parse_frame_set("1-20");
  job.chunk = 5;
  job.max_retries = 2;
  job.folder = dir / "job";
  return job;
}

TEST(FarmJob, TaskCommandsNameTheirFramesForCreaseRun) {
  TempDir dir;
  FarmJob job = sample_job(dir);
  job.frames = parse_frame_set("1-9x2,20");
  EXPECT_EQ(task_command_by_index(job, "$I", ""),
            (std::vector<std::string>{job.executable.string(), "run", job.graph.string(),
                                      "--frames", "1-9x2,20", "--chunk", "5", "--task", "$I"}));
  EXPECT_EQ(
      task_command_by_range(job, "-7", "12", "4"),
      (std::vector<std::string>{job.executable.string(), "run", job.graph.string(), "--frames",
                                "1-9x2,20", "--first=-7", "--last=12", "--threads", "4"}));
  EXPECT_EQ(job.task_count(), 2u);
  EXPECT_EQ(shell_quote("/a/b-c_d.exr"), "/a/b-c_d.exr");
  EXPECT_EQ(shell_quote("it's here"), "'it'\\''s here'");
  EXPECT_EQ(shell_command({"a b", "$X"}, {"$X"}), "'a b' $X");
}

/// Runs the Slurm script as task 3 of job 77 would run, against a stand-in scontrol and crease
/// that record their arguments; the stand-in crease exits with `exit_code` (kills itself with
/// SIGKILL for 137). Returns the script's exit status.
int run_slurm_task(const TempDir& dir, const std::string& script, int exit_code,
                   const std::string& restarts, const std::string& cpus) {
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  fs::remove(dir / "scontrol.args");
  fs::remove(dir / "crease.args");
  write_text(bin / "scontrol",
             fmt::format("#!/bin/sh\necho \"$@\" > '{}'\n", (dir / "scontrol.args").string()));
  write_text(bin / "fake-crease",
             fmt::format("#!/bin/sh\necho \"$@\" > '{}'\n{}\n", (dir / "crease.args").string(),
                         exit_code == 137 ? "kill -9 $$" : fmt::format("exit {}", exit_code)));
  fs::permissions(bin / "scontrol", fs::perms::owner_all);
  fs::permissions(bin / "fake-crease", fs::perms::owner_all);
  const fs::path file = write_text(dir / "task.sbatch", script);
  std::string env = fmt::format(
      "env -i PATH='{}':/usr/bin:/bin SLURM_ARRAY_JOB_ID=77 "
      "SLURM_ARRAY_TASK_ID=3",
      bin.string());
  if (!restarts.empty()) env += " SLURM_RESTART_COUNT=" + restarts;
  if (!cpus.empty()) env += " SLURM_CPUS_PER_TASK=" + cpus;
  const int status = std::system(
      fmt::format("{} bash '{}' > '{}' 2>&1", env, file.string(), (dir / "task.log").string())
          .c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(SlurmJob, ScriptIsAJobArrayOfOneTaskPerChunk) {
  TempDir dir;
  FarmJob job = sample_job(dir);
  std::string script = slurm_batch_script(job);
  EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(script.find("#SBATCH --array=0-3\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --job-name=crease-shot\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --requeue\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --output=" + (dir / "job/logs/%x-%A_%a.log").string()),
            std::string::npos);
  EXPECT_EQ(script.find("--partition"), std::string::npos);
  EXPECT_EQ(script.find("--cpus-per-task"), std::string::npos);
  job.partition = "render";
  job.cpus = 8;
  job.chunk = 7;
  script = slurm_batch_script(job);
  EXPECT_NE(script.find("#SBATCH --array=0-2\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --partition=render\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --cpus-per-task=8\n"), std::string::npos);
}

TEST(SlurmJob, TaskRunsItsChunkAndRequeuesItselfOnlyBelowTheCap) {
  TempDir dir;
  const FarmJob job = sample_job(dir);
  const std::string script = slurm_batch_script(job);
  const std::string expected_args =
      fmt::format("run {} --frames 1-20 --chunk 5 --task 3 --threads 4", job.graph.string());
  // Done at once: no requeue.
  EXPECT_EQ(run_slurm_task(dir, script, 0, "", "4"), 0);
  EXPECT_EQ(read_file(dir / "crease.args"), expected_args + "\n");
  EXPECT_FALSE(fs::exists(dir / "scontrol.args"));
  // Transient, first attempt (no SLURM_RESTART_COUNT yet): requeued.
  EXPECT_EQ(run_slurm_task(dir, script, 75, "", "4"), 75);
  EXPECT_EQ(read_file(dir / "scontrol.args"), "requeue 77_3\n") << read_file(dir / "task.log");
  // Killed (137 = 128 + SIGKILL, the OOM killer): requeued while below the cap.
  EXPECT_EQ(run_slurm_task(dir, script, 137, "1", "4"), 137);
  EXPECT_EQ(read_file(dir / "scontrol.args"), "requeue 77_3\n");
  // The cap: max_retries = 2 restarts already made, so it fails for good.
  EXPECT_EQ(run_slurm_task(dir, script, 75, "2", "4"), 75);
  EXPECT_FALSE(fs::exists(dir / "scontrol.args"));
  EXPECT_NE(read_file(dir / "task.log").find("after 2 retries"), std::string::npos);
  // Bad input and processing errors are not worth a retry.
  EXPECT_EQ(run_slurm_task(dir, script, 2, "", "4"), 2);
  EXPECT_EQ(run_slurm_task(dir, script, 1, "", "4"), 1);
  EXPECT_FALSE(fs::exists(dir / "scontrol.args"));
  // Threads follow the allocation; without one, every core the task may use.
  run_slurm_task(dir, script, 0, "", "");
  EXPECT_EQ(
      read_file(dir / "crease.args"),
      fmt::format("run {} --frames 1-20 --chunk 5 --task 3 --threads 0\n", job.graph.string()));
}

TEST(SlurmStatus, ParsesScontrolTasksAndPendingRanges) {
  const std::string text =
      "JobId=12 ArrayJobId=9 ArrayTaskId=2 JobName=crease-shot UserId=me(1000) JobState=COMPLETED "
      "Reason=None Dependency=(null) Requeue=1 Restarts=1 BatchFlag=1 ExitCode=0:0 "
      "NodeList=node3 BatchHost=node3\n"
      "JobId=10 ArrayJobId=9 ArrayTaskId=0 JobName=crease-shot JobState=RUNNING Reason=None "
      "Restarts=0 ExitCode=0:0 NodeList=node1\n"
      "JobId=9 ArrayJobId=9 ArrayTaskId=3-5,7%2 JobName=crease-shot JobState=PENDING "
      "Reason=Resources Restarts=0 ExitCode=0:0 NodeList=(null)\n"
      "JobId=11 ArrayJobId=9 ArrayTaskId=1 JobState=FAILED Reason=NonZeroExitCode Restarts=0 "
      "ExitCode=2:0 NodeList=node2\n";
  const std::vector<SlurmTask> tasks = parse_scontrol_jobs(text);
  ASSERT_EQ(tasks.size(), 4u);
  EXPECT_EQ(tasks[0].indices, std::vector<int>{2});
  EXPECT_EQ(tasks[0].restarts, 1);
  EXPECT_EQ(tasks[0].nodes, "node3");
  EXPECT_EQ(tasks[2].indices, (std::vector<int>{3, 4, 5, 7}));
  EXPECT_EQ(tasks[2].state, "PENDING");
  EXPECT_EQ(tasks[2].nodes, "");
  EXPECT_EQ(tasks[2].reason, "Resources");
  EXPECT_EQ(slurm_status_text("9", tasks),
            "Slurm job 9: 7 tasks: 1 COMPLETED, 1 FAILED, 4 PENDING, 1 RUNNING\n"
            "  task 0: RUNNING, on node1\n"
            "  task 1: FAILED (NonZeroExitCode), exit 2:0, on node2\n"
            "  task 2: COMPLETED, restarted 1 time, exit 0:0, on node3\n"
            "  task 3-5,7: PENDING (Resources)\n");
}

TEST(SlurmStatus, SacctAttemptsCountAsRestarts) {
  const std::vector<SlurmTask> tasks = parse_sacct_jobs(
      "9_0|COMPLETED|0:0|node1\n"
      "9_2|REQUEUED|0:0|node1\n"
      "9_2|REQUEUED|0:9|node2\n"
      "9_2|COMPLETED|0:0|node3\n"
      "9_[3-4]|PENDING|0:0|None assigned\n"
      "9_1|CANCELLED by 1000|0:15|node2\n");
  ASSERT_EQ(tasks.size(), 4u);
  EXPECT_EQ(tasks[1].indices, std::vector<int>{2});
  EXPECT_EQ(tasks[1].restarts, 2);
  EXPECT_EQ(tasks[1].state, "COMPLETED");
  EXPECT_EQ(tasks[1].nodes, "node3");
  EXPECT_EQ(tasks[2].indices, (std::vector<int>{3, 4}));
  EXPECT_EQ(tasks[2].nodes, "");
  EXPECT_EQ(tasks[3].state, "CANCELLED");
}

TEST(OpenCueJob, SpecHasOneLayerOverTheSetInChunks) {
  TempDir dir;
  FarmJob job = sample_job(dir);
  job.cpus = 4;
  const std::string spec = opencue_job_spec(job, {"feature", "sh010", "ana"});
  EXPECT_EQ(spec.rfind("<?xml version=\"1.0\"?>\n<!DOCTYPE spec PUBLIC \"SPI Cue Specification "
                       "Language\" \"http://localhost:8080/spcue/dtd/cjsl-1.12.dtd\">",
                       0),
            0u);
  for (const char* element :
       {"<show>feature</show>", "<shot>sh010</shot>", "<user>ana</user>",
        "<job name=\"crease-shot\">", "<maxretries>2</maxretries>",
        "<layer name=\"crease_run\" type=\"Render\">", "<range>1-20</range>", "<chunk>5</chunk>",
        "<cores>4</cores>", "&apos;--first=#FRAME_START#&apos;", "&apos;--last=#FRAME_END#&apos;",
        "&quot;${CUE_THREADS:-0}&quot;", "shot &amp; co"})
    EXPECT_NE(spec.find(element), std::string::npos) << element << "\n" << spec;
  // Well-formed as far as characters go: every & starts an entity, no raw < in text.
  for (std::size_t at = spec.find('&'); at != std::string::npos; at = spec.find('&', at + 1))
    EXPECT_TRUE(spec.compare(at, 5, "&amp;") == 0 || spec.compare(at, 6, "&apos;") == 0 ||
                spec.compare(at, 6, "&quot;") == 0 || spec.compare(at, 4, "&lt;") == 0 ||
                spec.compare(at, 4, "&gt;") == 0)
        << spec.substr(at, 8);
  EXPECT_EQ(spec.find("--"), spec.find("--frames"));  // none in a comment, where XML forbids it
}

TEST(DeadlineJob, FilesAreForTheCommandLinePlugin) {
  TempDir dir;
  const FarmJob job = sample_job(dir);
  const DeadlineFiles files = deadline_job_files(job);
  for (const char* line :
       {"Plugin=CommandLine\n", "Name=crease-shot\n", "Frames=1-20\n", "ChunkSize=5\n",
        "OverrideTaskFailureDetection=True\n", "FailureDetectionTaskErrors=3\n"})
    EXPECT_NE(files.job_info.find(line), std::string::npos) << line << files.job_info;
  EXPECT_NE(files.plugin_info.find("Executable=" + job.executable.string() + "\n"),
            std::string::npos);
  EXPECT_NE(files.plugin_info.find(fmt::format(
                "Arguments=run \"{}\" --frames 1-20 --first=<STARTFRAME> --last=<ENDFRAME>\n",
                job.graph.string())),
            std::string::npos)
      << files.plugin_info;
  FarmJob quoted = job;
  quoted.graph = dir / "a\"b.json";
  expect_bad_input([&] { deadline_job_files(quoted); }, {"a\"b.json", "double quote"});
}

}  // namespace
}  // namespace crease
