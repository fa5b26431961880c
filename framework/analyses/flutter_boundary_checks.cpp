// Checks of [flutter_boundary] beyond its parameter table, run by `check`
// and `run` alike (model::SectionCheck): search ranges that are reversed or
// empty, a sweep list given together with its range keys, a design point
// that is not a pair.
#include <string>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"

namespace astromic::analyses {

namespace {

std::string number(double x) { return results::format_number(x); }

void check_bounds(model::SectionCheck& check, const std::string& min_key,
                  const std::string& max_key, const std::string& unit) {
  const auto& p = check.values();
  if (!p.has(min_key) || !p.has(max_key)) return;
  const double lo = p.get_real(min_key), hi = p.get_real(max_key);
  if (!(hi > lo)) {
    check.error(max_key, "the search range is reversed or empty: " + max_key + " = " + number(hi) +
                             unit + " must exceed " + min_key + " = " + number(lo) + unit);
  }
}

// `list_key` or the range `prefix`_start/_stop/_points: not both; the list
// not empty; the range with stop > start when it has more than one point.
void check_list_or_range(model::SectionCheck& check, const std::string& list_key,
                         const std::string& prefix) {
  const auto& p = check.values();
  const std::string start = prefix + "_start", stop = prefix + "_stop", points = prefix + "_points";
  if (check.given(list_key)) {
    for (const auto& key : {start, stop, points}) {
      if (check.given(key))
        check.error(
            key, "give " + list_key + " or the range " + prefix + "_start/_stop/_points, not both");
    }
    if (p.has(list_key) && p.get_real_array(list_key).empty()) {
      check.error(list_key, "empty list: give one or more values");
    }
    return;
  }
  if (!p.has(start) || !p.has(stop) || !p.has(points)) return;
  if (p.get_int(points) > 1 && !(p.get_real(stop) > p.get_real(start))) {
    check.error(stop, "the range is reversed or empty: " + stop + " = " + number(p.get_real(stop)) +
                          " must exceed " + start + " = " + number(p.get_real(start)) +
                          " (or set " + points + " = 1)");
  }
}

}  // namespace

void check_flutter_boundary(model::SectionCheck& check) {
  check_mode_settings(check);
  const auto& p = check.values();
  const bool over_speed = !p.has("sweep") || p.get_string("sweep") == "rotor_speed";
  if (over_speed) {
    check_bounds(check, "rotor_speed_min_rad_s", "rotor_speed_max_rad_s", " rad/s");
    check_list_or_range(check, "axial_mach", "axial_mach");
  } else {
    check_bounds(check, "axial_mach_min", "axial_mach_max", "");
    check_list_or_range(check, "rotor_speed_rad_s", "rotor_speed");
  }
  if (p.has("design_point")) {
    const auto dp = p.get_real_array("design_point");
    if (dp.size() != 2) {
      check.error("design_point", "expected [rotor_speed_rpm, axial_mach] (2 numbers), got " +
                                      std::to_string(dp.size()));
    }
  }
  if (p.has("stability_map") && p.get_bool("stability_map")) {
    for (const char* prefix : {"map_rotor_speed", "map_axial_mach"}) {
      const std::string start = std::string(prefix) + "_start",
                        stop = std::string(prefix) + "_stop";
      if (p.has(start) && p.has(stop) && !(p.get_real(stop) > p.get_real(start))) {
        check.error(stop, "the map range is reversed or empty: " + stop + " = " +
                              number(p.get_real(stop)) + " must exceed " + start + " = " +
                              number(p.get_real(start)));
      }
    }
  }
}

}  // namespace astromic::analyses
