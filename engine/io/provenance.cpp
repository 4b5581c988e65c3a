#include "io/provenance.hpp"

#include <ctime>

#include "io/version.hpp"
#include "sim/physics_version.hpp"

namespace vibrochute {

std::string utc_now() {
  std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

void write_provenance(H5File& f, const Scene& scene, const Provenance& p) {
  f.attr("/", "format", "vibrochute-" + p.kind + "-1");
  f.attr("/", "engine_version", std::string(engine_version()));
  f.attr("/", "git_hash", std::string(git_hash()));
  f.attr("/", "git_dirty", std::string(git_dirty() ? "true" : "false"));
  f.attr("/", "physics_version", static_cast<std::int64_t>(kPhysicsVersion));
  f.attr("/", "scene", to_toml(scene));
  f.attr("/", "seed", scene.seed);
  f.attr("/", "base_seed", scene.base.seed);
  f.attr("/", "command_line", p.command_line);
  f.attr("/", "created_utc", utc_now());
  f.attr("/", "units", std::string("length d, time sqrt(d/g), velocity sqrt(g d), mass m_d (grain of diameter d)"));
}

}  // namespace vibrochute
