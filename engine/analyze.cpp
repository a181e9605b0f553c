#include "engine/analyze.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "controllers/analysis.hpp"
#include "controllers/care.hpp"
#include "controllers/lqr.hpp"
#include "config/yaml_map.hpp"
#include "drones/model.hpp"

namespace dronesim {
namespace {

using nlohmann::json;

json matrix_json(const Eigen::MatrixXd& M) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(row);
  }
  return rows;
}

json eigen_json(const Eigen::MatrixXd& A) {
  const ctrl::EigenReport r = ctrl::analyse_eigenvalues(A);
  json ev = json::array();
  for (const auto& l : r.eigenvalues) ev.push_back({l.real(), l.imag()});
  return {{"eigenvalues", ev}, {"stability", ctrl::to_string(r.stability)}, {"verdict", r.verdict}};
}

json lqr_json(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const ctrl::CareSolution s = ctrl::solve_care(A, B, Q, R);
  json j;
  j["Q"] = matrix_json(Q);
  j["R"] = matrix_json(R);
  j["solved"] = s.ok;
  j["residual"] = s.residual;
  if (s.P.size() == 0) return j;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> pe(0.5 * (s.P + s.P.transpose()));
  j["P"] = matrix_json(s.P);
  j["P_symmetric"] = (s.P - s.P.transpose()).norm() <= 1e-12 * std::max(1.0, s.P.norm());
  j["P_min_eigenvalue"] = pe.eigenvalues().minCoeff();
  j["K"] = matrix_json(s.K);
  j["closed_loop"] = eigen_json(A - B * s.K);
  return j;
}

/// Systems are small lessons: the cost of a gain is a Lyapunov solve through a Kronecker
/// product (n^2 x n^2, O(n^6)), 20 MB and about a second at 40 states, 205 GB at 400.
constexpr std::size_t kMaxDimension = 40;
/// Entries beyond this lose the eigenvalues to overflow in the balancing (|-1e308| gave 0).
constexpr double kMaxEntry = 1e100;

double entry(const YamlMap& m, const YAML::Node& n, const std::string& field) {
  const double v = m.number_at(n, field);
  if (std::abs(v) > kMaxEntry) m.fail_at(n, field, "must be at most 1e100 in magnitude");
  return v;
}

/// A matrix from YAML: a list of rows, or (diagonal = true) a list of numbers for a diagonal.
Eigen::MatrixXd read_matrix(const YamlMap& m, const char* key, bool diagonal_ok) {
  const YAML::Node n = m.get(key);
  if (!n.IsSequence() || n.size() == 0) m.fail(key, "expected a matrix (a list of rows)");
  if (n.size() > kMaxDimension) m.fail(key, "at most 40 rows (the analysis grows as n^6)");
  if (n[0].IsScalar()) {
    if (!diagonal_ok) m.fail(key, "expected a matrix (a list of rows)");
    Eigen::VectorXd d(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) d[i] = entry(m, n[i], std::string(key) + "[" + std::to_string(i) + "]");
    return d.asDiagonal();
  }
  const std::size_t cols = n[0].size();
  if (!n[0].IsSequence() || cols == 0) m.fail_at(n[0], key, "rows must be non-empty lists of numbers");
  if (cols > kMaxDimension) m.fail_at(n[0], key, "at most 40 columns (the analysis grows as n^6)");
  Eigen::MatrixXd M(n.size(), cols);
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsSequence() || n[i].size() != cols) m.fail_at(n[i], key, "rows must all have " + std::to_string(cols) + " entries");
    for (std::size_t k = 0; k < cols; ++k) {
      M(i, k) = entry(m, n[i][k], std::string(key) + "[" + std::to_string(i) + "][" + std::to_string(k) + "]");
    }
  }
  return M;
}

json analyze_system(const YamlMap& m) {
  json j;
  j["kind"] = "system";
  j["name"] = m.string("name", "system");
  if (m.has("description")) j["description"] = m.string("description");
  const Eigen::MatrixXd A = read_matrix(m, "A", false);
  if (A.rows() != A.cols()) m.fail("A", "must be square");
  j["A"] = matrix_json(A);
  j["open_loop"] = eigen_json(A);
  if (!m.has("B")) {
    for (const char* k : {"Q", "R", "x0", "gains"}) {
      if (m.has(k)) m.fail(k, "needs B (the input matrix)");
    }
    return j;
  }
  const Eigen::MatrixXd B = read_matrix(m, "B", false);
  if (B.rows() != A.rows()) m.fail("B", "must have as many rows as A");
  j["B"] = matrix_json(B);
  Eigen::MatrixXd Q, R;
  if (m.has("Q") != m.has("R")) m.fail(m.has("Q") ? "R" : "Q", "Q and R come together");
  if (m.has("Q")) {
    Q = read_matrix(m, "Q", true);
    R = read_matrix(m, "R", true);
    if (Q.rows() != A.rows() || Q.cols() != A.rows()) m.fail("Q", "must be n x n");
    if (R.rows() != B.cols() || R.cols() != B.cols()) m.fail("R", "must be m x m");
    if ((Q - Q.transpose()).norm() > 1e-12 || Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q).eigenvalues().minCoeff() < -1e-12) {
      m.fail("Q", "must be symmetric positive semidefinite");
    }
    if ((R - R.transpose()).norm() > 1e-12 || Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(R).eigenvalues().minCoeff() <= 0) {
      m.fail("R", "must be symmetric positive definite");
    }
    j["lqr"] = lqr_json(A, B, Q, R);
  }
  Eigen::VectorXd x0;
  if (m.has("x0")) {
    x0 = m.vector("x0", static_cast<int>(A.rows()));
    j["x0"] = std::vector<double>(x0.data(), x0.data() + x0.size());
  }
  if (m.has("gains")) {
    const YAML::Node gains = m.get("gains");
    if (!gains.IsSequence()) m.fail("gains", "expected a list of gain matrices");
    j["gains"] = json::array();
    for (std::size_t i = 0; i < gains.size(); ++i) {
      YAML::Node holder;
      holder["K"] = gains[i];
      const YamlMap g(holder, m.file(), "gains[" + std::to_string(i) + "]");
      const Eigen::MatrixXd K = read_matrix(g, "K", false);
      g.finish();
      if (K.rows() != B.cols() || K.cols() != A.rows()) m.fail_at(gains[i], "gains", "each gain must be m x n");
      json gj;
      gj["K"] = matrix_json(K);
      gj["closed_loop"] = eigen_json(A - B * K);
      if (Q.size() && x0.size()) {
        const double J = ctrl::lqr_cost(A, B, Q, R, K, x0);
        gj["cost_from_x0"] = std::isfinite(J) ? json(J) : json(nullptr);
      }
      j["gains"].push_back(gj);
    }
  }
  return j;
}

json analyze_model(const std::string& path, const AnalyzeOptions& opt) {
  const QuadrotorModel q = load_model(path);
  const ctrl::VehicleParams veh = q.vehicle(opt.gravity);
  const ctrl::Linearization lin = ctrl::hover_linearization(veh);
  json j;
  j["kind"] = "quadrotor";
  j["model"] = q.name;
  j["hover"] = {{"thrust_N", veh.mass * veh.gravity},
                {"rotor_speed_rad_s", q.hover_speed()},
                {"rotor_speed_rpm", q.hover_speed() * 60.0 / (2.0 * M_PI)}};
  j["linearization"] = {{"state", {"x", "y", "z", "vx", "vy", "vz", "phi_x", "phi_y", "phi_z", "wx", "wy", "wz"}},
                        {"input", {"f - m g", "tau_x", "tau_y", "tau_z"}},
                        {"note", "rigid body at hover with the model's drag; input is the wrench (motor lag left out)"},
                        {"A", matrix_json(lin.A)},
                        {"B", matrix_json(lin.B)}};
  j["open_loop"] = eigen_json(lin.A);
  ctrl::LqrSettings s = q.controller.lqr;
  if (opt.q) s.q = *opt.q;
  if (opt.r) s.r = *opt.r;
  // The same design the `lqr` controller flies: the rigid body plus the motor lag.
  const ctrl::LqrDesign design = ctrl::design_hover_lqr(veh, s);
  j["lqr"] = lqr_json(design.A, design.B, design.Q, design.R);
  j["lqr"]["note"] = design.motor_states ? "design model: the 12 rigid-body states plus the 4 produced-wrench states of the motor lag "
                                           "(tau = " +
                                               std::to_string(veh.motor_tau) + " s); K is 4 x 16, its first 12 columns act on x"
                                         : "design model: the 12 rigid-body states";
  ctrl::ControllerConfig c = q.controller;
  j["cascaded"] = eigen_json(ctrl::cascaded_closed_loop(c, veh));
  j["cascaded"]["note"] =
      "plant + position PID + geometric attitude, continuous time, 15 states (12 + 3 integrators); "
      "loop rates and motor lag left out";
  return j;
}

std::string complex_str(const json& ev) {
  char buf[64];
  const double re = ev[0].get<double>(), im = ev[1].get<double>();
  if (im == 0.0) std::snprintf(buf, sizeof buf, "%.4g", re);
  else std::snprintf(buf, sizeof buf, "%.4g%+.4gj", re, im);
  return buf;
}

void put_eigen(std::ostringstream& o, const char* title, const json& e) {
  o << title << ":";
  for (const auto& ev : e["eigenvalues"]) o << " " << complex_str(ev);
  o << "\n  -> " << e["verdict"].get<std::string>() << "\n";
}

void put_matrix(std::ostringstream& o, const char* title, const json& M) {
  o << title << " =\n";
  double biggest = 0.0;
  for (const auto& row : M) {
    for (const auto& v : row) biggest = std::max(biggest, std::abs(v.get<double>()));
  }
  for (const auto& row : M) {
    o << "  [";
    for (std::size_t k = 0; k < row.size(); ++k) {
      char buf[32];
      const double v = row[k].get<double>();
      // Round-off (1e-30 next to 50) prints as 0; the JSON keeps the exact numbers.
      std::snprintf(buf, sizeof buf, "%s%10.4g", k ? " " : "", std::abs(v) < 1e-12 * biggest ? 0.0 : v);
      o << buf;
    }
    o << " ]\n";
  }
}

}  // namespace

json analyze_file(const std::string& path, const AnalyzeOptions& options) {
  if (path.ends_with(".urdf") || path.ends_with(".URDF")) return analyze_model(path, options);
  const YAML::Node root = load_yaml_file(path);
  if (root["rotors"]) return analyze_model(path, options);
  const YamlMap m(root, path, "");
  if (!m.has("A")) m.fail("A", "required field is missing (a system file needs A; a model file needs rotors)");
  json j = analyze_system(m);
  m.finish();
  return j;
}

std::string format_analysis(const json& j) {
  std::ostringstream o;
  if (j["kind"] == "quadrotor") {
    o << "model: " << j["model"].get<std::string>() << "\n";
    o << "hover: thrust " << j["hover"]["thrust_N"].get<double>() << " N, rotor speed " << j["hover"]["rotor_speed_rad_s"].get<double>()
      << " rad/s (" << j["hover"]["rotor_speed_rpm"].get<double>() << " rpm)\n";
    o << "linearisation at hover: x = [p, v, phi, w_B] (12), u = [f - m g, tau] (4); " << j["linearization"]["note"].get<std::string>()
      << "\n";
    put_eigen(o, "open-loop eigenvalues", j["open_loop"]);
  } else {
    o << "system: " << j["name"].get<std::string>() << "\n";
    if (j.contains("description")) o << j["description"].get<std::string>() << "\n";
    put_matrix(o, "A", j["A"]);
    put_eigen(o, "open-loop eigenvalues", j["open_loop"]);
  }
  if (j.contains("lqr")) {
    const json& l = j["lqr"];
    o << "LQR: " << (l["solved"].get<bool>() ? "solved" : "FAILED") << ", CARE residual " << l["residual"].get<double>();
    if (l.contains("P_min_eigenvalue")) {
      o << ", P symmetric " << (l["P_symmetric"].get<bool>() ? "yes" : "no") << ", min eig(P) " << l["P_min_eigenvalue"].get<double>();
    }
    o << "\n";
    if (l.contains("note")) o << "  (" << l["note"].get<std::string>() << ")\n";
    if (l.contains("K")) {
      if (j["kind"] != "quadrotor") put_matrix(o, "P", l["P"]);
      put_matrix(o, "K", l["K"]);
      put_eigen(o, "closed-loop eigenvalues (A - B K)", l["closed_loop"]);
    }
  }
  if (j.contains("cascaded")) {
    put_eigen(o, "cascaded PID + geometric closed-loop eigenvalues", j["cascaded"]);
    o << "  (" << j["cascaded"]["note"].get<std::string>() << ")\n";
  }
  if (j.contains("gains")) {
    for (const auto& g : j["gains"]) {
      put_matrix(o, "gain K", g["K"]);
      put_eigen(o, "  closed-loop eigenvalues", g["closed_loop"]);
      if (g.contains("cost_from_x0")) {
        o << "  cost J = x0' P_K x0 = "
          << (g["cost_from_x0"].is_null() ? std::string("inf") : std::to_string(g["cost_from_x0"].get<double>())) << "\n";
      }
    }
  }
  return o.str();
}

}  // namespace dronesim
