// SPDX-License-Identifier: Apache-2.0
// `crease farm submit GRAPH.json --frames SET --chunk N [--engine slurm|opencue|deadline]
// [--dry-run]` and `crease farm status JOBID`: a pipeline graph handed to a farm's own engine.
// The engine-neutral job (pipeline/farm_job.h) is built here; each engine only writes its files.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <pwd.h>
#include <unistd.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/program.h"
#include "cli/runtime/step_command.h"
#include "io/atomic_output.h"
#include "io/frame_set.h"
#include "io/message_value.h"
#include "io/pipeline_graph.h"
#include "nodes/error.h"
#include "pipeline/deadline_job.h"
#include "pipeline/frame_chunks.h"
#include "pipeline/frame_plan.h"
#include "pipeline/opencue_job.h"
#include "pipeline/slurm_job.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

/// Submitting checks every frame's plan (a few microseconds a frame and step, one plan in memory
/// at a time): 4 to 6 s for a million frames of a one-step graph, while the engines' files hold
/// only the frame set's text. More frames than this in one job is a mistake more often than a
/// job, and would take minutes to check.
constexpr std::size_t kMaxJobFrames = 1'000'000;

struct SubmitOptions {
  std::string graph, frames, engine = "slurm", partition, name, out, executable;
  std::string show = "crease", shot, user;
  int chunk = 0, max_retries = 3, cpus = 0;
  bool dry_run = false;
};

/// `text` with every character an engine may refuse in a job name replaced by '_'.
std::string job_name_from(const std::string& text) {
  std::string name;
  for (char c : text)
    name +=
        std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ? c : '_';
  return name;
}

std::string user_name() {
  if (const char* user = std::getenv("USER"); user && *user) return user;
  if (const passwd* pw = ::getpwuid(::getuid()); pw && pw->pw_name) return pw->pw_name;
  return "crease";
}

void write_job_file(const fs::path& path, const std::string& text) {
  AtomicOutput out(path, {});
  out.commit_text(text);
  fmt::print(stderr, "crease farm: wrote {}\n", path.string());
}

/// Slurm's MaxArraySize, or 0 when it cannot be read (no client tools, no controller).
long max_array_size() {
  const ProgramResult config = run_program({"scontrol", "show", "config"});
  if (!config.started || config.status != 0) return 0;
  const std::size_t at = config.out.find("MaxArraySize");
  if (at == std::string::npos) return 0;
  const std::size_t eq = config.out.find('=', at);
  return eq == std::string::npos ? 0 : std::strtol(config.out.c_str() + eq + 1, nullptr, 10);
}

/// Sites cap a job array's indices below MaxArraySize: a job with more tasks is refused here,
/// with the chunk that would fit, rather than by sbatch.
void require_array_fits(const FarmJob& job) {
  if (long cap = max_array_size(); cap > 0 && long(job.task_count()) > cap)
    throw_bad_input(fmt::format(
        "{} tasks, but this cluster's MaxArraySize is {} (array indices 0 to {}): give --chunk {} "
        "or more",
        job.task_count(), cap, cap - 1, (job.frames.size() + std::size_t(cap) - 1) / cap));
}

void submit_to_slurm(const FarmJob& job, const fs::path& script) {
  const ProgramResult sbatch = run_program({"sbatch", "--parsable", script.string()});
  if (!sbatch.started)
    throw_processing(
        fmt::format("sbatch could not be started ({}): are Slurm's client tools "
                    "installed? The script is {}",
                    sbatch.err, script.string()));
  if (sbatch.status != 0)
    throw Error(ErrorKind::Transient, fmt::format("sbatch {} failed (exit {}): {}", script.string(),
                                                  sbatch.status, sbatch.err));
  const std::string id = sbatch.out.substr(0, sbatch.out.find_first_of(";\n"));
  std::printf("%s\n", id.c_str());
  std::fflush(stdout);
  fmt::print(stderr,
             "crease farm: submitted Slurm job {} ({} task{}, frames {} in chunks of {}); "
             "`crease farm status {}` follows it\n",
             id, job.task_count(), job.task_count() == 1 ? "" : "s", frame_set_text(job.frames),
             job.chunk, id);
}

/// The files of one engine's job: each file's name in the job folder and its text.
using JobFiles = std::vector<std::pair<std::string, std::string>>;

/// The job's files for `o.engine`, made before anything is written: an engine refuses a value it
/// cannot carry (pipeline/job_text.h) by throwing, and then no file and no folder appear.
JobFiles engine_files(const SubmitOptions& o, const FarmJob& job, const std::string& stem) {
  if (o.engine == "slurm") return {{job.name + ".sbatch", slurm_batch_script(job)}};
  if (o.engine == "opencue") {
    const OpenCueOwner owner{o.show, o.shot.empty() ? job_name_from(stem) : o.shot,
                             o.user.empty() ? user_name() : o.user};
    return {{job.name + ".opencue.xml", opencue_job_spec(job, owner)}};
  }
  const DeadlineFiles files = deadline_job_files(job);
  return {{job.name + ".job_info.job", files.job_info},
          {job.name + ".plugin_info.job", files.plugin_info}};
}

void submit(const SubmitOptions& o) {
  // The same checks `crease run` makes, before anything reaches the farm.
  const PipelineGraph graph = read_pipeline_graph(o.graph);
  const StepCommands commands(graph);
  if (o.frames.empty()) throw_bad_input("--frames: give the frames to render, e.g. 1001-1100");
  FarmJob job;
  job.frames = parse_frame_set(o.frames);
  if (job.frames.size() > kMaxJobFrames)
    throw_bad_input(fmt::format(
        "--frames {}: {} frames; a job takes at most {} (every frame's files are checked before "
        "it is submitted): submit the set as several jobs",
        quote_for_message(o.frames), job.frames.size(), kMaxJobFrames));
  job.chunk = o.chunk;
  chunk_count(job.frames.size(), o.chunk);  // checks the chunk
  // Frame by frame, keeping one plan at a time: a set of millions of frames is checked in the
  // memory of one. With --force off a step runs only when an output of its own, or of a step it
  // reads from, is missing, so a frame where no step would run is complete.
  std::size_t complete = 0;
  bool first = true;
  for_each_frame_plan(graph, job.frames, false, [&](FramePlan& plan) {
    if (first)
      for (const PlannedStep& planned : plan.steps) commands.check(planned.step, planned.files);
    first = false;
    const auto runs = [](const PlannedStep& planned) { return planned.run; };
    if (std::none_of(plan.steps.begin(), plan.steps.end(), runs)) ++complete;
  });
  if (o.engine != "slurm" && !o.dry_run)
    throw_bad_input(fmt::format(
        "--engine {}: Crease writes this engine's job files, your site's tools submit them ({}); "
        "give --dry-run",
        o.engine,
        o.engine == "deadline" ? "deadlinecommand JOB_INFO PLUGIN_INFO"
                               : "OpenCue's API, opencue.api.launchSpec"));
  if (o.engine == "slurm" && !o.dry_run) require_array_fits(job);

  const fs::path graph_path = fs::absolute(o.graph).lexically_normal();
  const std::string stem = graph_path.stem().string();
  job.name = job_name_from(o.name.empty() ? "crease-" + stem : o.name);
  job.executable = o.executable.empty() ? fs::read_symlink("/proc/self/exe")
                                        : fs::absolute(o.executable).lexically_normal();
  job.graph = graph_path;
  job.max_retries = o.max_retries;
  job.cpus = o.cpus;
  job.partition = o.partition;
  job.folder = o.out.empty() ? graph_path.parent_path() / (stem + ".farm")
                             : fs::absolute(o.out).lexically_normal();
  const JobFiles files = engine_files(o, job, stem);

  std::error_code ec;
  fs::create_directories(job.folder / "logs", ec);
  if (ec)
    throw_bad_input(fmt::format("{}: cannot create the job folder: {}",
                                quote_for_message(job.folder.string()), ec.message()));
  if (complete > 0)
    fmt::print(stderr, "crease farm: {} of {} frames are already complete; their tasks skip them\n",
               complete, job.frames.size());
  for (const auto& [name, text] : files) write_job_file(job.folder / name, text);

  const fs::path first_file = job.folder / files.front().first;
  if (o.engine == "slurm" && o.dry_run)
    fmt::print(stderr, "crease farm: dry run; submit with: sbatch {}\n", first_file.string());
  else if (o.engine == "slurm")
    submit_to_slurm(job, first_file);
  else if (o.engine == "deadline")
    fmt::print(stderr, "crease farm: submit with: deadlinecommand {} {}\n", first_file.string(),
               (job.folder / files.back().first).string());
}

void status(const std::string& job_id) {
  if (job_id.empty() || job_id.find_first_not_of("0123456789_") != std::string::npos)
    throw_bad_input(fmt::format("{} is not a Slurm job id", quote_for_message(job_id)));
  // scontrol knows live jobs and those finished within MinJobAge; sacct (when the cluster keeps
  // accounting) knows the rest.
  const ProgramResult live = run_program({"scontrol", "show", "job", "--oneliner", job_id});
  if (!live.started)
    throw_processing(
        fmt::format("scontrol could not be started ({}): are Slurm's client tools "
                    "installed?",
                    live.err));
  std::vector<SlurmTask> tasks =
      live.status == 0 ? parse_scontrol_jobs(live.out) : std::vector<SlurmTask>{};
  if (tasks.empty()) {
    const ProgramResult past =
        run_program({"sacct", "--jobs", job_id, "--allocations", "--duplicates", "--noheader",
                     "--parsable2", "--format=JobID,State,ExitCode,NodeList"});
    if (past.started && past.status == 0) tasks = parse_sacct_jobs(past.out);
  }
  if (tasks.empty()) {
    if (live.err.find("Invalid job id") != std::string::npos)
      throw_bad_input(
          fmt::format("Slurm knows no job {} (finished jobs are forgotten after "
                      "MinJobAge unless the cluster keeps accounting)",
                      job_id));
    throw Error(ErrorKind::Transient, fmt::format("scontrol show job {} failed (exit {}): {}",
                                                  job_id, live.status, live.err));
  }
  std::fputs(slurm_status_text(job_id, tasks).c_str(), stdout);
}

}  // namespace

void add_farm_command(CLI::App& app, CommandContext&) {
  CLI::App* farm = app.add_subcommand(
      "farm",
      "Hand a pipeline graph to a render farm's engine (Slurm; OpenCue and Deadline files)");
  farm->require_subcommand(1);

  auto o = std::make_shared<SubmitOptions>();
  CLI::App* sub = farm->add_subcommand(
      "submit",
      "Submit GRAPH.json over a frame set, one task per chunk of frames, each running "
      "`crease run` on its chunk; Slurm: a job array with capped retries");
  sub->add_option("graph", o->graph, "GRAPH.json (its tasks read it when they start)")->required();
  sub->add_option("--frames", o->frames,
                  "Frames: 1001-1100, 1-100x2, 1,5,10-20 (at most a million in one job)")
      ->required();
  sub->add_option("--chunk", o->chunk, "Frames per task")->required()->check(kPositive);
  sub->add_option("--engine", o->engine, "slurm (default), opencue or deadline")
      ->check(CLI::IsMember({"slurm", "opencue", "deadline"}));
  sub->add_flag("--dry-run", o->dry_run, "Write the job files, submit nothing");
  sub->add_option("--partition", o->partition, "Slurm partition");
  sub->add_option("--max-retries", o->max_retries,
                  "Further attempts of a task that failed transiently (exit 75) or was killed "
                  "(default 3)")
      ->check(kNonNegative);
  sub->add_option("--cpus-per-task", o->cpus,
                  "Cores per task (Slurm --cpus-per-task; tasks run that many threads)")
      ->check(kPositive);
  sub->add_option("--name", o->name, "Job name (default crease-GRAPH)");
  sub->add_option("--out", o->out,
                  "Folder for the job files and logs (default GRAPH.farm beside the graph)");
  sub->add_option("--executable", o->executable,
                  "The crease program the farm's machines run (default: this one)");
  sub->add_option("--show", o->show, "OpenCue show (default crease)");
  sub->add_option("--shot", o->shot, "OpenCue shot (default: the graph's name)");
  sub->add_option("--user", o->user, "OpenCue user (default: $USER)");
  sub->callback([o] { submit(*o); });

  auto job_id = std::make_shared<std::string>();
  CLI::App* st = farm->add_subcommand(
      "status", "Summarise a Slurm job's tasks: how many in each state, retries, failures");
  st->add_option("job", *job_id, "Slurm job id, as `crease farm submit` printed it")->required();
  st->callback([job_id] { status(*job_id); });
}

}  // namespace crease
