// A line map as bytes and back: what a work unit of the distributed
// flutter boundary returns (analyses/stability_map.hpp).
#include "analyses/stability_map.hpp"
#include "model/distributed.hpp"

namespace astromic::analyses {

namespace {

void put_mode(model::ByteWriter& w, const CascadeMode& m) {
  const EigenSummary& s = m.summary;
  w.real(s.gamma.real()).real(s.gamma.imag()).real(s.mu_bar).real(s.nu_bar).real(s.frequency_hz);
  w.real(s.damping_ratio).integer(s.ibpa_index).real(s.ibpa_deg);
  w.integer(static_cast<int>(s.family));
  for (double f : s.family_fraction) w.real(f);
  w.reals(s.blade_participation);
  w.integer(m.iterations).integer(m.converged ? 1 : 0).real(m.omega_aero_rad_s);
  w.integer(m.fixed_points).integer(m.fixed_point_scan ? 1 : 0);
  w.reals(m.fixed_point_frequencies_rad_s).real(m.structural_frequency_rad_s);
  w.text(m.iteration_note);
}

CascadeMode get_mode(model::ByteReader& r) {
  CascadeMode m;
  EigenSummary& s = m.summary;
  const double re = r.real(), im = r.real();
  s.gamma = {re, im};
  s.mu_bar = r.real();
  s.nu_bar = r.real();
  s.frequency_hz = r.real();
  s.damping_ratio = r.real();
  s.ibpa_index = static_cast<int>(r.integer());
  s.ibpa_deg = r.real();
  s.family = static_cast<ModeFamily>(r.integer());
  for (double& f : s.family_fraction) f = r.real();
  s.blade_participation = r.reals();
  m.iterations = static_cast<int>(r.integer());
  m.converged = r.integer() != 0;
  m.omega_aero_rad_s = r.real();
  m.fixed_points = static_cast<int>(r.integer());
  m.fixed_point_scan = r.integer() != 0;
  m.fixed_point_frequencies_rad_s = r.reals();
  m.structural_frequency_rad_s = r.real();
  m.iteration_note = r.text();
  return m;
}

}  // namespace

std::string encode_line_map(const LineMap& map) {
  model::ByteWriter w;
  w.real(map.fixed).integer(map.sustained).integer(map.first).integer(map.evaluations);
  w.integer(map.unconverged ? 1 : 0);
  w.integer(static_cast<std::int64_t>(map.breakpoints.size()));
  for (const Breakpoint& b : map.breakpoints) {
    w.integer(b.kind == Breakpoint::Kind::transonic ? 0 : 1).real(b.x).integer(b.strip);
    w.real(b.span_fraction).real(b.mach_limit).integer(b.phase_index).real(b.ibpa_deg);
    w.real(b.frequency_hz);
  }
  w.integer(static_cast<std::int64_t>(map.samples.size()));
  for (const MapSample& s : map.samples) {
    w.real(s.x).real(s.mu_bar);
    put_mode(w, s.critical);
    w.integer(static_cast<std::int64_t>(s.least_stable.size()));
    for (const CascadeMode& m : s.least_stable) put_mode(w, m);
    w.integer(static_cast<std::int64_t>(s.strip_models.size()));
    for (const std::string& t : s.strip_models) w.text(t);
    w.reals(s.strip_span).integer(s.unconverged ? 1 : 0).text(s.unconverged_note);
    w.integer(static_cast<std::int64_t>(s.phases.size()));
    for (int r : s.phases) w.integer(r);
    w.reals(s.phase_bound);
  }
  w.integer(static_cast<std::int64_t>(map.intervals.size()));
  for (const UnstableInterval& iv : map.intervals) {
    w.real(iv.start).real(iv.end).real(iv.width).real(iv.peak_mu_bar);
    put_mode(w, iv.critical);
    w.real(iv.start_mu_bar);
    put_mode(w, iv.start_mode);
    w.text(iv.kind).text(iv.start_kind).text(iv.end_kind).text(iv.entered_from).text(iv.detail);
    w.integer(iv.sustained ? 1 : 0).integer(iv.unconverged ? 1 : 0);
  }
  return w.take();
}

LineMap decode_line_map(const std::string& bytes) {
  model::ByteReader r(bytes);
  LineMap map;
  map.fixed = r.real();
  map.sustained = static_cast<int>(r.integer());
  map.first = static_cast<int>(r.integer());
  map.evaluations = static_cast<int>(r.integer());
  map.unconverged = r.integer() != 0;
  map.breakpoints.resize(static_cast<std::size_t>(r.integer()));
  for (Breakpoint& b : map.breakpoints) {
    b.kind = r.integer() == 0 ? Breakpoint::Kind::transonic : Breakpoint::Kind::resonance;
    b.x = r.real();
    b.strip = static_cast<int>(r.integer());
    b.span_fraction = r.real();
    b.mach_limit = r.real();
    b.phase_index = static_cast<int>(r.integer());
    b.ibpa_deg = r.real();
    b.frequency_hz = r.real();
  }
  map.samples.resize(static_cast<std::size_t>(r.integer()));
  for (MapSample& s : map.samples) {
    s.x = r.real();
    s.mu_bar = r.real();
    s.critical = get_mode(r);
    s.least_stable.resize(static_cast<std::size_t>(r.integer()));
    for (CascadeMode& m : s.least_stable) m = get_mode(r);
    s.strip_models.resize(static_cast<std::size_t>(r.integer()));
    for (std::string& t : s.strip_models) t = r.text();
    s.strip_span = r.reals();
    s.unconverged = r.integer() != 0;
    s.unconverged_note = r.text();
    s.phases.resize(static_cast<std::size_t>(r.integer()));
    for (int& p : s.phases) p = static_cast<int>(r.integer());
    s.phase_bound = r.reals();
  }
  map.intervals.resize(static_cast<std::size_t>(r.integer()));
  for (UnstableInterval& iv : map.intervals) {
    iv.start = r.real();
    iv.end = r.real();
    iv.width = r.real();
    iv.peak_mu_bar = r.real();
    iv.critical = get_mode(r);
    iv.start_mu_bar = r.real();
    iv.start_mode = get_mode(r);
    iv.kind = r.text();
    iv.start_kind = r.text();
    iv.end_kind = r.text();
    iv.entered_from = r.text();
    iv.detail = r.text();
    iv.sustained = r.integer() != 0;
    iv.unconverged = r.integer() != 0;
  }
  return map;
}

}  // namespace astromic::analyses
