// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace crease {

/// Makes SIGTERM, SIGINT and SIGHUP stop the process promptly without leaving half-written files:
/// the signals are blocked in every thread and one thread waits for them; when one arrives it
/// removes every unfinished output's temporary (remove_unfinished_temporaries), says so on
/// stderr, and ends the process by that same signal, so a parent (a shell, Slurm) sees a death
/// by SIGTERM as it would without Crease's help. Call it first thing in main, before any thread
/// exists: threads inherit the blocked mask. Programs started later (run_program) get the
/// signals back.
void stop_cleanly_on_termination_signals();

}  // namespace crease
