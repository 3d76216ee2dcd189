// SPDX-License-Identifier: MIT
// The JSON a verification study prints (read by validation/run_all, which writes the Markdown page and the
// plot). One object per study:
//   {"study", "title", "kind": "verification", "equation", "source", "setup", "notes",
//    "checks": [{"name", "measured", "expected", "tolerance", "pass"}],
//    "tables": [{"title", "columns": [...], "rows": [[...], ...]}],
//    "plots":  [{"title", "xlabel", "ylabel", "xlog", "ylog",
//                "series": [{"label", "x": [...], "y": [...], "style"}]}],
//    "pass": bool, "wall_s": float}
// A non-finite number is written as null; a check whose measured value is null fails.
#pragma once

#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "granutherm/io/json.hpp"

namespace gt::verify {

using io::Json;

/// A number for the JSON: null when not finite (NaN or inf are not JSON).
inline Json num(double x) {
  return std::isfinite(x) ? Json(x) : Json(nullptr);
}
inline Json nums(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(num(x));
  return a;
}

/// One plot panel; `style` is a matplotlib format string ("o", "-", "s--").
struct Plot {
  Json j = Json::object();
  Plot(const std::string& title, const std::string& xlabel, const std::string& ylabel, bool xlog = false,
       bool ylog = false) {
    j["title"] = title;
    j["xlabel"] = xlabel;
    j["ylabel"] = ylabel;
    j["xlog"] = xlog;
    j["ylog"] = ylog;
    j["series"] = Json::array();
  }
  Plot& series(const std::string& label, const std::vector<double>& x, const std::vector<double>& y,
               const std::string& style) {
    Json s = Json::object();
    s["label"] = label;
    s["x"] = nums(x);
    s["y"] = nums(y);
    s["style"] = style;
    j["series"].push_back(std::move(s));
    return *this;
  }
};

struct Table {
  Json j = Json::object();
  Table(const std::string& title, std::vector<std::string> columns) {
    j["title"] = title;
    Json c = Json::array();
    for (auto& s : columns) c.push_back(Json(std::move(s)));
    j["columns"] = std::move(c);
    j["rows"] = Json::array();
  }
  /// Cells: numbers or strings.
  Table& row(std::vector<Json> cells) {
    j["rows"].push_back(Json(std::move(cells)));
    return *this;
  }
  /// A row of numbers, optionally ending in one text cell.
  Table& row_of(const std::vector<double>& cells, const std::string& last_text = "") {
    Json r = nums(cells);
    if (!last_text.empty()) r.push_back(Json(last_text));
    j["rows"].push_back(std::move(r));
    return *this;
  }
};

class Report {
 public:
  Report(const std::string& study, const std::string& title) : start_(std::chrono::steady_clock::now()) {
    j_["study"] = study;
    j_["title"] = title;
    j_["kind"] = "verification";
    j_["equation"] = "";
    j_["source"] = "";
    j_["setup"] = "";
    j_["notes"] = "";
    j_["checks"] = Json::array();
    j_["tables"] = Json::array();
    j_["plots"] = Json::array();
  }
  Report& equation(const std::string& s) { return text("equation", s); }
  Report& source(const std::string& s) { return text("source", s); }
  Report& setup(const std::string& s) { return text("setup", s); }
  Report& note(const std::string& s) { return text("notes", s); }

  /// |measured - expected| <= tol.
  bool check_near(const std::string& name, double measured, double expected, double tol,
                  const std::string& tolerance_text) {
    const bool ok = std::isfinite(measured) && std::abs(measured - expected) <= tol;
    return add(name, num(measured), num(expected), tolerance_text, ok);
  }
  /// |measured - expected| <= rel |expected|.
  bool check_rel(const std::string& name, double measured, double expected, double rel,
                 const std::string& tolerance_text) {
    return check_near(name, measured, expected, rel * std::abs(expected), tolerance_text);
  }
  /// lo <= measured <= hi; `expected` says what the bound means.
  bool check_range(const std::string& name, double measured, double lo, double hi,
                   const std::string& expected, const std::string& tolerance_text) {
    const bool ok = std::isfinite(measured) && measured >= lo && measured <= hi;
    return add(name, num(measured), Json(expected), tolerance_text, ok);
  }
  /// measured <= bound.
  bool check_below(const std::string& name, double measured, double bound, const std::string& expected,
                   const std::string& tolerance_text) {
    const bool ok = std::isfinite(measured) && measured <= bound;
    return add(name, num(measured), Json(expected), tolerance_text, ok);
  }

  void table(Table t) { j_["tables"].push_back(std::move(t.j)); }
  void plot(Plot p) { j_["plots"].push_back(std::move(p.j)); }

  Json finish() {
    bool all = true;
    for (const auto& c : j_["checks"].as_array()) all = all && c.at("pass").as_bool();
    j_["pass"] = all && !j_["checks"].as_array().empty();
    j_["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return j_;
  }

 private:
  Report& text(const char* key, const std::string& s) {
    std::string cur = j_[key].as_string();
    j_[key] = cur.empty() ? s : cur + "\n\n" + s;
    return *this;
  }
  bool add(const std::string& name, Json measured, Json expected, const std::string& tol, bool ok) {
    Json c = Json::object();
    c["name"] = name;
    c["measured"] = std::move(measured);
    c["expected"] = std::move(expected);
    c["tolerance"] = tol;
    c["pass"] = ok;
    j_["checks"].push_back(std::move(c));
    return ok;
  }
  Json j_ = Json::object();
  std::chrono::steady_clock::time_point start_;
};

/// Least-squares slope and intercept of y = a + b x.
inline std::pair<double, double> linear_fit(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {(sy - b * sx) / n, b};
}
/// Slope of log y over log x (the observed order of a power law).
inline double log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> lx, ly;
  for (std::size_t i = 0; i < x.size(); ++i) lx.push_back(std::log(x[i])), ly.push_back(std::log(y[i]));
  return linear_fit(lx, ly).second;
}

// Studies (dem_studies.cpp, thermal_studies.cpp, bath_study.cpp).
Json study_restitution();
Json study_hertz();
Json study_incline();
Json study_rolling();
Json study_energy_dt();
Json study_conduction_slab();
Json study_conduction_cylinder();
Json study_conduction_sphere();
Json study_two_body();
Json study_water_bath();

}  // namespace gt::verify
