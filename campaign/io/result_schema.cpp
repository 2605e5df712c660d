// The one writer and the one reader of a result file's /case group.
#include "campaign/io/result_schema.hpp"

#include "campaign/io/h5_io.hpp"
#include "core/error.hpp"

namespace dicamp::campaign::result_schema {

std::string ResultCase::levels_text() const {
  std::string s;
  for (std::size_t a = 0; a < levels.size(); ++a)
    s += (a ? "," : "") + levels[a].first + "=" + levels[a].second;
  return s;
}

namespace {

void set(H5Writer& h5, const Attr& a, double v) { h5.set_attr(a.object, a.name, v); }
void set(H5Writer& h5, const Attr& a, std::int64_t v) { h5.set_attr(a.object, a.name, v); }
void set(H5Writer& h5, const Attr& a, std::string_view v) { h5.set_attr(a.object, a.name, v); }

void write_parameters(H5Writer& h5, const std::vector<CaseParameter>& parameters) {
  h5.create_group(kCaseParameters.path);
  for (const CaseParameter& p : parameters) {
    switch (p.kind) {
      case CaseParameter::integer:
        h5.set_attr(kCaseParameters.path, p.key, p.integer_value);
        break;
      case CaseParameter::number:
        h5.set_attr(kCaseParameters.path, p.key, p.number_value);
        break;
      case CaseParameter::text:
        h5.set_attr(kCaseParameters.path, p.key, std::string_view(p.text_value));
        break;
    }
  }
}

}  // namespace

void write_result_case(H5Writer& h5, const ResultCase& c) {
  h5.create_group(kCase.path);
  set(h5, kCaseIdentity, c.id);
  set(h5, kCaseWaveSeed, static_cast<std::int64_t>(c.wave_seed));
  set(h5, kCaseWeight, c.weight);
  set(h5, kCaseExposure, c.exposure_s_per_cycle);
  set(h5, kCasePhases, c.phases);
  set(h5, kCaseSeaState, c.sea_state);
  set(h5, kCaseHeading, c.heading_deg);
  set(h5, kCaseSpeed, c.speed_kn);
  if (c.true_wind_speed_kn && c.true_wind_from_deg) {
    set(h5, kCaseTrueWindSpeed, *c.true_wind_speed_kn);
    set(h5, kCaseTrueWindFrom, *c.true_wind_from_deg);
  }
  if (!c.levels.empty()) {
    std::vector<std::string> axes, levels;
    for (const auto& [axis, level] : c.levels) {
      axes.push_back(axis);
      levels.push_back(level);
    }
    h5.write_strings(kCaseAxis.path, axes);
    h5.write_strings(kCaseLevel.path, levels);
  }
  write_parameters(h5, c.parameters);
}

ResultCase read_result_case(const H5Reader& h5) {
  if (!h5.exists(kCase.path))
    throw RunError(h5.path() + ": no " + kCase.path + " group (a result of a dicamp before " +
                   kCase.path + "): run the campaign again into a new folder");
  auto text = [&](const Attr& a) { return h5.attr_string(a.object, a.name); };
  auto number = [&](const Attr& a) { return h5.attr_double(a.object, a.name); };
  ResultCase c;
  c.id = text(kCaseIdentity);
  c.wave_seed = static_cast<std::uint64_t>(h5.attr_int(kCaseWaveSeed.object, kCaseWaveSeed.name));
  c.weight = number(kCaseWeight);
  c.exposure_s_per_cycle = number(kCaseExposure);
  c.phases = text(kCasePhases);
  c.sea_state = text(kCaseSeaState);
  c.heading_deg = number(kCaseHeading);
  c.speed_kn = number(kCaseSpeed);
  if (h5.has_attr(kCaseTrueWindSpeed.object, kCaseTrueWindSpeed.name) &&
      h5.has_attr(kCaseTrueWindFrom.object, kCaseTrueWindFrom.name)) {
    c.true_wind_speed_kn = number(kCaseTrueWindSpeed);
    c.true_wind_from_deg = number(kCaseTrueWindFrom);
  }
  if (h5.exists(kCaseAxis.path)) {
    const std::vector<std::string> axes = h5.read_strings(kCaseAxis.path),
                                   levels = h5.read_strings(kCaseLevel.path);
    if (axes.size() != levels.size())
      throw RunError(h5.path() + ": " + kCaseAxis.path + " and " + kCaseLevel.path +
                     " differ in length");
    for (std::size_t a = 0; a < axes.size(); ++a) c.levels.emplace_back(axes[a], levels[a]);
  }
  return c;
}

}  // namespace dicamp::campaign::result_schema
