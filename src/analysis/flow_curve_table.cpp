#include "analysis/flow_curve_table.h"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <istream>
#include <map>
#include <ostream>
#include <stdexcept>

namespace rheo::analysis {
namespace {

struct QuantityColumn {
  const char* name;
  MeanWithError RheologyQuantities::*member;
};

constexpr QuantityColumn kQuantityColumns[] = {
    {"eta_r", &RheologyQuantities::eta_r},       {"eta_n", &RheologyQuantities::eta_n},
    {"N1", &RheologyQuantities::n1},             {"N2", &RheologyQuantities::n2},
    {"mu_m", &RheologyQuantities::mu_m},         {"J", &RheologyQuantities::viscous_number},
    {"pressure", &RheologyQuantities::pressure},
};

constexpr QuantityColumn kControlledColumns[] = {
    {"shear_rate_measured", &RheologyQuantities::shear_rate},
    {"volume_fraction", &RheologyQuantities::volume_fraction},
    {"shear_stress", &RheologyQuantities::shear_stress},
    {"P_yy", &RheologyQuantities::pressure_yy},
    {"mu_yy", &RheologyQuantities::mu_yy},
    {"J_yy", &RheologyQuantities::viscous_number_yy},
};

bool any_controlled(const std::vector<FlowCurveRow>& rows) {
  for (const FlowCurveRow& r : rows)
    if (r.control != ControlMode::rate) return true;
  return false;
}

std::string quoted(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string number(double v) { return fmt::format("{:.17g}", v); }

// RFC 4180 fields of one record; a quoted field may span lines.
bool read_record(std::istream& in, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  bool in_quotes = false, any = false;
  char c;
  while (in.get(c)) {
    any = true;
    if (in_quotes) {
      if (c == '"') {
        if (in.peek() == '"') {
          in.get(c);
          field += '"';
        } else {
          in_quotes = false;
        }
      } else {
        field += c;
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else if (c == '\n') {
      break;
    } else if (c != '\r') {
      field += c;
    }
  }
  if (!any) return false;
  fields.push_back(field);
  return true;
}

double parse_number(const std::string& text, const std::string& column) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    throw std::runtime_error("flow-curve CSV: bad number '" + text + "' in column " + column);
  return v;
}

}  // namespace

std::vector<std::string> flow_curve_csv_columns() {
  std::vector<std::string> c = {"point", "phi", "shear_rate", "n_replicas"};
  for (const auto& q : kQuantityColumns) {
    c.emplace_back(q.name);
    c.push_back(std::string(q.name) + "_err");
  }
  c.emplace_back("flags");
  return c;
}

std::vector<std::string> controlled_csv_columns() {
  std::vector<std::string> c = {"control", "target", "eta_f"};
  for (const auto& q : kControlledColumns) {
    c.emplace_back(q.name);
    c.push_back(std::string(q.name) + "_err");
  }
  return c;
}

void write_flow_curve_csv(std::ostream& out, const std::vector<FlowCurveRow>& rows) {
  const bool controlled = any_controlled(rows);
  auto columns = flow_curve_csv_columns();
  if (controlled)
    for (const std::string& c : controlled_csv_columns()) columns.push_back(c);
  for (std::size_t k = 0; k < columns.size(); ++k) out << (k ? "," : "") << columns[k];
  out << '\n';
  for (const FlowCurveRow& r : rows) {
    out << quoted(r.point) << ',' << number(r.phi) << ',' << number(r.shear_rate) << ','
        << r.n_replicas;
    for (const auto& q : kQuantityColumns) {
      const MeanWithError& v = r.quantities.*(q.member);
      out << ',' << number(v.mean) << ',' << number(v.std_error);
    }
    out << ',' << quoted(to_string(r.flags));
    if (controlled) {
      out << ',' << to_string(r.control) << ',' << number(r.target) << ',' << number(r.eta_f);
      for (const auto& q : kControlledColumns) {
        const MeanWithError& v = r.quantities.*(q.member);
        out << ',' << number(v.mean) << ',' << number(v.std_error);
      }
    }
    out << '\n';
  }
}

std::vector<FlowCurveRow> read_flow_curve_csv(std::istream& in) {
  std::vector<std::string> fields;
  if (!read_record(in, fields)) throw std::runtime_error("flow-curve CSV: empty input");
  std::map<std::string, std::size_t> column;
  for (std::size_t k = 0; k < fields.size(); ++k) column[fields[k]] = k;
  for (const std::string& name : flow_curve_csv_columns())
    if (!column.count(name)) throw std::runtime_error("flow-curve CSV: missing column " + name);
  const bool controlled = column.count("control") > 0;
  if (controlled)
    for (const std::string& name : controlled_csv_columns())
      if (!column.count(name)) throw std::runtime_error("flow-curve CSV: missing column " + name);

  std::vector<FlowCurveRow> rows;
  while (read_record(in, fields)) {
    if (fields.size() == 1 && fields[0].empty()) continue;  // blank line
    if (fields.size() < column.size())
      throw std::runtime_error("flow-curve CSV: short record " + std::to_string(rows.size() + 1));
    const auto get = [&](const std::string& name) -> const std::string& {
      return fields[column.at(name)];
    };
    FlowCurveRow r;
    r.point = get("point");
    r.phi = parse_number(get("phi"), "phi");
    r.shear_rate = parse_number(get("shear_rate"), "shear_rate");
    r.n_replicas = static_cast<std::size_t>(parse_number(get("n_replicas"), "n_replicas"));
    for (const auto& q : kQuantityColumns) {
      MeanWithError& v = r.quantities.*(q.member);
      v.mean = parse_number(get(q.name), q.name);
      v.std_error = parse_number(get(std::string(q.name) + "_err"), std::string(q.name) + "_err");
    }
    try {
      r.flags = parse_quality_flags(get("flags"));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("flow-curve CSV: ") + e.what());
    }
    if (controlled) {
      const auto mode = parse_control_mode(get("control"));
      if (!mode)
        throw std::runtime_error("flow-curve CSV: unknown control '" + get("control") + "'");
      r.control = *mode;
      r.target = parse_number(get("target"), "target");
      r.eta_f = parse_number(get("eta_f"), "eta_f");
      for (const auto& q : kControlledColumns) {
        MeanWithError& v = r.quantities.*(q.member);
        v.mean = parse_number(get(q.name), q.name);
        v.std_error = parse_number(get(std::string(q.name) + "_err"), std::string(q.name) + "_err");
      }
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

void write_flow_curve_csv(const std::filesystem::path& path,
                          const std::vector<FlowCurveRow>& rows) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  write_flow_curve_csv(out, rows);
  if (!out) throw std::runtime_error("error writing " + path.string());
}

std::vector<FlowCurveRow> read_flow_curve_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return read_flow_curve_csv(in);
}

}  // namespace rheo::analysis
