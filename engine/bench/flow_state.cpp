#include "bench/flow_state.hpp"

#include <cstdio>
#include <filesystem>

#include "app/make_simulation.hpp"
#include "campaign/plan.hpp"
#include "io/base_file.hpp"
#include "io/checkpoint.hpp"
#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"
#include "setup/initial_packing.hpp"

namespace vibrochute::bench {

std::unique_ptr<Simulation> flowing_state(const std::string& source_dir, const std::vector<std::string>& sets,
                                          double settle, bool ledger) {
  const Scene scene = load_scene(source_dir + "/campaigns/scenes/paper.toml", sets);
  // The base pour takes tens of seconds: cached too, keyed by the scene's base section.
  std::filesystem::create_directories("build/bench");
  const std::string base_cache = "build/bench/base-" + hash_hex(to_toml(scene)) + ".h5";
  if (!std::filesystem::exists(base_cache)) {
    write_base_file(base_cache + ".partial", build_bumpy_base(scene), scene, Provenance{"vibrochute_bench", "base"});
    std::filesystem::rename(base_cache + ".partial", base_cache);
  }
  const BumpyBase base = read_base_file(base_cache);
  auto sim = std::make_unique<Simulation>(make_simulation(scene, base));
  const std::string cache = "build/bench/flow-" + hash_hex(to_toml(scene) + std::to_string(settle)) + ".h5";
  auto with_ledger = [&] {
    if (!ledger) return std::move(sim);
    auto led = std::make_unique<Simulation>(make_simulation(scene, base, {.ledger = true}));
    read_simulation_state(H5File::open(cache), "/state", *led, /*ledger=*/false);  // the sums start at zero
    return led;
  };
  if (std::filesystem::exists(cache)) {
    read_simulation_state(H5File::open(cache), "/state", *sim);
    return with_ledger();
  }
  std::fprintf(stderr, "bench: preparing a flowing state (%g time units), cached in %s\n", settle, cache.c_str());
  sim->setup();
  sim->run(static_cast<std::int64_t>(settle / scene.run.dt));
  const auto builds = sim->neighbors().builds();
  while (sim->neighbors().builds() == builds) sim->step();  // checkpoints sit just after a rebuild
  {
    auto f = H5File::create(cache + ".partial");
    write_simulation_state(f, "/state", *sim);
  }
  std::filesystem::rename(cache + ".partial", cache);
  return with_ledger();
}

}  // namespace vibrochute::bench
