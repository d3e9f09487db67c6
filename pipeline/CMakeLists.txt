# SPDX-License-Identifier: Apache-2.0
# Pipeline graphs over frames and the farm: planning a run (order, checks, what to skip), cutting
# a frame set into tasks, and each farm engine's job files. No CLI11 and no process control:
# cli/commands/run.cpp and cli/commands/farm.cpp do the running and the submitting.
add_library(crease_pipeline STATIC
  deadline_job.cpp
  farm_job.cpp
  frame_chunks.cpp
  frame_plan.cpp
  job_text.cpp
  opencue_job.cpp
  slurm_job.cpp)
target_link_libraries(crease_pipeline PUBLIC crease_io)
crease_fuzz_coverage(TARGETS crease_pipeline)
