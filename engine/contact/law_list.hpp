#pragma once
// The laws of one contact slot (normal, tangential), as a compile-time list: the one place a law is
// registered. The scene's accepted names, the instantiation a simulation runs, its kernel name and
// the LAMMPS / LIGGGHTS pair style are all derived from the list and the laws' own names.
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vibrochute {

// What a law is called: by scenes, in kernel names, by LAMMPS and by LIGGGHTS 3.8.
struct LawNames {
  std::string_view scene;             // the value of contact.normal / contact.tangential
  std::string_view summary;           // what `vibrochute keys` says of it ("" for nothing)
  std::string_view kernel;            // its part of Simulation::kernel_name()
  std::string_view lammps;            // its part of LAMMPS's `pair_style gran/<normal>/<tangential>`
  std::string_view liggghts;          // LIGGGHTS's `pair_style gran model <normal> tangential <tangential>`
  std::string_view liggghts_options;  // the keywords it adds to that line (each with a leading space)
};

template <class... Laws>
struct LawList {
  static constexpr std::array<LawNames, sizeof...(Laws)> names{Laws::names...};

  static bool contains(std::string_view scene) { return ((scene == Laws::names.scene) || ...); }

  // Calls f(Law{}) for the law a scene names and returns what f returns.
  template <class F>
  static auto visit(std::string_view scene, F&& f) {
    return visit_from<F, Laws...>(scene, f);
  }

  // The names of the law a scene names.
  static const LawNames& names_of(std::string_view scene) {
    for (const LawNames& n : names)
      if (n.scene == scene) return n;
    throw_unknown(scene);
  }

  // The accepted names for an error message: "a" or "b", "a", "b" or "c".
  static std::string alternatives() {
    std::string s;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (k > 0) s += k + 1 == names.size() ? " or " : ", ";
      s += '"';
      s += names[k].scene;
      s += '"';
    }
    return s;
  }

  // The schema's documentation of the key: "a (summary) | b".
  static std::string summary() {
    std::string s;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (k > 0) s += " | ";
      s += names[k].scene;
      if (!names[k].summary.empty()) {
        s += " (";
        s += names[k].summary;
        s += ')';
      }
    }
    return s;
  }

 private:
  template <class F, class First, class... Rest>
  static auto visit_from(std::string_view scene, F& f) {
    if (scene == First::names.scene) return f(First{});
    if constexpr (sizeof...(Rest) > 0)
      return visit_from<F, Rest...>(scene, f);
    else
      throw_unknown(scene);
  }
  [[noreturn]] static void throw_unknown(std::string_view scene) {
    std::string what = "unknown contact law \"";
    what += scene;
    what += "\" (known: ";
    what += alternatives();
    what += ')';
    throw std::invalid_argument(what);
  }
};

}  // namespace vibrochute
