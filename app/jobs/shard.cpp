#include "app/jobs/shard.h"

#include "app/scene/json_reader.h"

namespace finray::app {

Shard resolve_shard(const std::string& spec, const std::function<const char*(const char*)>& getenv) {
  auto number = [](const char* what, const std::string& s) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
      throw SceneError(std::string(what) + ": \"" + s + "\" is not a whole number");
    return std::stoi(s);
  };
  Shard shard;
  if (!spec.empty()) {
    const auto slash = spec.find('/');
    if (slash == std::string::npos) throw SceneError("--shard \"" + spec + "\": expected INDEX/COUNT, e.g. 0/4");
    shard = {number("--shard", spec.substr(0, slash)), number("--shard", spec.substr(slash + 1))};
    if (shard.count < 1 || shard.index >= shard.count)
      throw SceneError("--shard \"" + spec + "\": the index must be in 0 .. COUNT-1");
    return shard;
  }
  auto env = [&](const char* name) -> std::string {
    const char* v = getenv(name);
    return v ? v : "";
  };
  if (const std::string id = env("SLURM_ARRAY_TASK_ID"); !id.empty()) {
    const std::string lo = env("SLURM_ARRAY_TASK_MIN"), count = env("SLURM_ARRAY_TASK_COUNT");
    if (count.empty()) throw SceneError("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
    shard = {number("SLURM_ARRAY_TASK_ID", id) - (lo.empty() ? 0 : number("SLURM_ARRAY_TASK_MIN", lo)),
             number("SLURM_ARRAY_TASK_COUNT", count)};
  } else if (const std::string index = env("JOB_COMPLETION_INDEX"); !index.empty()) {
    const std::string count = env("FINRAY_SHARD_COUNT");
    if (count.empty())
      throw SceneError("JOB_COMPLETION_INDEX is set but FINRAY_SHARD_COUNT (the Job's completions) is not");
    shard = {number("JOB_COMPLETION_INDEX", index), number("FINRAY_SHARD_COUNT", count)};
  } else {
    return shard;
  }
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count)
    throw SceneError("array job index " + std::to_string(shard.index) + " is outside 0 .. " +
                     std::to_string(shard.count - 1));
  return shard;
}

std::vector<int> shard_frames(const std::vector<int>& frames, Shard shard) {
  std::vector<int> mine;
  for (std::size_t k = std::size_t(shard.index); k < frames.size(); k += std::size_t(shard.count))
    mine.push_back(frames[k]);
  return mine;
}

}  // namespace finray::app
