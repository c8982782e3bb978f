// Which of a shot's frames this process renders when many share the shot:
// from --shard, or from the array job's environment (Slurm, Kubernetes).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace finray::app {

struct Shard {
  int index = 0;  // 0-based
  int count = 1;
};
// The shard from "--shard I/N" (I 0-based), or when `spec` is empty from the
// environment of an array job: SLURM_ARRAY_TASK_ID (less SLURM_ARRAY_TASK_MIN)
// of SLURM_ARRAY_TASK_COUNT, or Kubernetes' JOB_COMPLETION_INDEX of
// FINRAY_SHARD_COUNT (the Job's completions, passed in by its spec).
// `getenv` is a parameter so tests can supply an environment.
Shard resolve_shard(const std::string& spec, const std::function<const char*(const char*)>& getenv);
// Every count-th frame of the list, starting at the index-th.
std::vector<int> shard_frames(const std::vector<int>& frames, Shard shard);

}  // namespace finray::app
