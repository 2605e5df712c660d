// configs/sn_curves.toml -> SnLibraryEntry (the file's comments cite the tables).
#include "campaign/post/sn_library.hpp"

#include <cstdio>

#include "campaign/config/toml_reader.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {

// The text of configs/sn_curves.toml (generated at configure time: CMakeLists.txt).
extern const char* const kSnCurvesToml;

namespace {

constexpr std::string_view kDataFile = "configs/sn_curves.toml";

std::string category_text(double mpa) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", mpa);
  return b;
}

SnLibraryEntry dnv_two_lines(const TomlTableReader& t, std::string_view environment, double knee) {
  SnLibraryEntry e;
  e.id = "DNV-RP-C203:" + t.required_string("curve") + ":" + std::string(environment);
  e.lines.slopes = {t.required_double("m1"), t.required_double("m2")};
  e.lines.log_a = {t.required_double("log_a1"), t.required_double("log_a2")};
  e.fatigue_limit_mpa = t.required_double("fatigue_limit_mpa");
  e.lines.thickness_exponent = t.required_double("k");
  e.lines.reference_thickness_mm = t.required_double("t_ref_mm");
  e.nominal_knee_cycles = knee;
  return e;
}

SnLibraryEntry dnv_one_line(const TomlTableReader& t) {
  SnLibraryEntry e;
  e.id = "DNV-RP-C203:" + t.required_string("curve") + ":free_corrosion";
  e.lines.slopes = {t.required_double("m")};
  e.lines.log_a = {t.required_double("log_a")};
  e.lines.thickness_exponent = t.required_double("k");
  e.lines.reference_thickness_mm = t.required_double("t_ref_mm");
  return e;
}

void read_en1993(const TomlTableReader& t, std::vector<SnLibraryEntry>& out) {
  const double n_ref = t.required_double("reference_cycles");
  const double cutoff = t.required_double("cutoff_cycles");
  const std::vector<double> normal = t.double_array("normal_slopes");
  const std::vector<double> knees = t.double_array("normal_knee_cycles");
  const std::vector<double> shear = t.double_array("shear_slopes");
  for (double c : t.double_array("normal_categories_mpa")) {
    SnLibraryEntry e;
    e.id = "EN1993-1-9:" + category_text(c);
    e.detail_category = true;
    e.basquin = postproc::detail_category_curve(c, n_ref, normal, knees, cutoff);
    e.nominal_knee_cycles = knees.empty() ? 0.0 : knees.front();
    out.push_back(std::move(e));
  }
  for (double c : t.double_array("shear_categories_mpa")) {
    SnLibraryEntry e;
    e.id = "EN1993-1-9:" + category_text(c) + ":shear";
    e.detail_category = true;
    e.basquin = postproc::detail_category_curve(c, n_ref, shear, {}, cutoff);
    out.push_back(std::move(e));
  }
}

void check_entry(const SnLibraryEntry& e) {
  const auto error =
      e.detail_category ? postproc::validate(e.basquin, e.id) : postproc::validate(e.lines, e.id);
  if (error) throw InputError(std::string(kDataFile) + ": " + *error);
}

std::vector<SnLibraryEntry> parse_library() {
  const TomlDocument doc = TomlDocument::parse_string(kSnCurvesToml, std::string(kDataFile));
  const TomlTableReader root = doc.root();
  std::vector<SnLibraryEntry> out;
  const TomlTableReader dnv = root.required_table("dnv_rp_c203");
  const double air_knee = dnv.required_double("air_knee_cycles");
  const double cp_knee = dnv.required_double("seawater_cp_knee_cycles");
  for (const TomlTableReader& t : dnv.table_array("air"))
    out.push_back(dnv_two_lines(t, "air", air_knee));
  for (const TomlTableReader& t : dnv.table_array("seawater_cp"))
    out.push_back(dnv_two_lines(t, "seawater_cp", cp_knee));
  for (const TomlTableReader& t : dnv.table_array("free_corrosion")) out.push_back(dnv_one_line(t));
  read_en1993(root.required_table("en1993_1_9"), out);
  root.finish();
  for (const SnLibraryEntry& e : out) check_entry(e);
  return out;
}

}  // namespace

const std::vector<SnLibraryEntry>& sn_library() {
  static const std::vector<SnLibraryEntry> library = parse_library();
  return library;
}

bool is_library_name(std::string_view name) {
  return name.starts_with("DNV-RP-C203:") || name.starts_with("EN1993-1-9:");
}

const SnLibraryEntry* find_library_curve(std::string_view id) {
  for (const SnLibraryEntry& e : sn_library())
    if (e.id == id) return &e;
  return nullptr;
}

std::string library_names(std::string_view prefix) {
  std::string out;
  for (const SnLibraryEntry& e : sn_library())
    if (e.id.starts_with(prefix)) out += (out.empty() ? "" : ", ") + e.id;
  return out;
}

postproc::SnCurve make_library_curve(const SnLibraryEntry& e, double thickness_mm) {
  if (e.detail_category) return postproc::make_sn_curve(e.basquin);
  return postproc::make_sn_curve(e.lines, thickness_mm);
}

}  // namespace dicamp::campaign
