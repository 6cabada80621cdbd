#include "design_store/design_store.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include "supervisor_free/design_error.h"
#include "supervisor_free/switching_bounds.h"

namespace fdir::design_store {
namespace {

namespace sf = supervisor_free;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using nlohmann::json;

constexpr const char* kFormat = "fdir-ch5-design";
constexpr int kVersion = 1;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string MatrixText(const MatrixXd& X) {
  std::string s = std::to_string(X.rows()) + " " + std::to_string(X.cols());
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (Eigen::Index j = 0; j < X.cols(); ++j) s.append(" ").append(Num(X(i, j)));
  return s;
}

std::string ListText(const std::vector<double>& v) {
  std::string s = std::to_string(v.size());
  for (double x : v) s.append(" ").append(Num(x));
  return s;
}

json MatrixJson(const MatrixXd& X) {
  json data = json::array();
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (Eigen::Index j = 0; j < X.cols(); ++j) data.push_back(X(i, j));
  return {{"rows", X.rows()}, {"cols", X.cols()}, {"data", data}};
}

MatrixXd MatrixFrom(const json& j, const std::string& what) {
  const auto r = j.at("rows").get<Eigen::Index>(), c = j.at("cols").get<Eigen::Index>();
  const auto& d = j.at("data");
  if (r < 0 || c < 0 || static_cast<Eigen::Index>(d.size()) != r * c)
    throw DesignStoreError(what + ": data has " + std::to_string(d.size()) + " entries for " + std::to_string(r) +
                           " x " + std::to_string(c));
  MatrixXd X(r, c);
  for (Eigen::Index i = 0; i < r; ++i)
    for (Eigen::Index k = 0; k < c; ++k) X(i, k) = d.at(static_cast<size_t>(i * c + k)).get<double>();
  return X;
}

StoredCh5Design Parse(const std::string& path, const json& j) {
  if (j.value("format", "") != kFormat || j.value("version", 0) != kVersion)
    throw DesignStoreError("design file " + path + ": not a " + kFormat + " version " + std::to_string(kVersion) +
                           " file");
  StoredCh5Design d;
  d.method = j.at("method").get<std::string>();
  d.M = j.at("M").get<int>();
  d.follower_ids = j.at("follower_ids").get<std::vector<int>>();
  for (int id : d.follower_ids) d.K2.push_back(MatrixFrom(j.at("K2").at(std::to_string(id)), "K2"));
  d.c = MatrixFrom(j.at("c"), "c");
  d.lambda_bar = j.at("lambda_bar").get<double>();
  d.Pa = MatrixFrom(j.at("P_a"), "P_a");
  d.Qa = MatrixFrom(j.at("Q_a"), "Q_a");
  for (const json& P : j.at("P")) d.P.push_back(MatrixFrom(P, "P"));
  for (const json& L : j.at("lambda")) d.lambda.push_back(MatrixFrom(L, "lambda"));
  const json& cert = j.at("certificate");
  d.certificate.lyapunov_max_eig = cert.at("lyapunov_max_eig").get<std::vector<double>>();
  d.certificate.closed_loop_max_real = cert.at("closed_loop_max_real").get<std::vector<double>>();
  d.certificate.tolerance = cert.at("tolerance").get<double>();
  d.certificate.certified = cert.at("certified").get<bool>();
  d.bmi_residual = j.at("bmi_residual").get<double>();
  d.bound = j.at("bound").get<double>();
  d.vc_x0 = j.at("vc_x0").get<double>();
  d.iterations = j.at("iterations").get<int>();
  d.solve_ms = j.at("solve_ms").get<double>();
  d.input_hash = j.at("input_hash").get<std::string>();
  return d;
}

}  // namespace

uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string CanonicalInputText(const Ch5DesignInputs& in) {
  std::ostringstream os;
  os << "fdir-ch5-design-inputs v1\n";
  os << "A=" << MatrixText(in.A) << "\nB=" << MatrixText(in.B) << "\nF=" << MatrixText(in.F)
     << "\nQ=" << MatrixText(in.Q) << "\nQ2=" << MatrixText(in.Q2) << "\n";
  os << "epsilon2=" << Num(in.epsilon2) << "\nc_bar=" << Num(in.c_bar) << "\nc_min=" << Num(in.c_min) << "\n";
  os << "method=" << in.method << "\nM=" << in.M << "\nx0=" << MatrixText(in.x0) << "\n";
  std::set<int> followers;
  for (size_t k = 0; k < in.graphs.size(); ++k) {
    const sf::Graph& g = in.graphs[k];
    std::set<std::pair<int, int>> edges;
    for (const sf::Edge& e : g.edges)
      edges.insert(g.undirected ? std::pair{std::min(e.from, e.to), std::max(e.from, e.to)} : std::pair{e.from, e.to});
    os << "graph=";
    if (in.graph_names.empty())
      os << "G" << k + 1;
    else
      os << in.graph_names.at(k);
    os
       << " leader=" << (g.leader ? std::to_string(*g.leader) : "none") << (g.undirected ? " undirected" : " directed");
    for (const auto& [from, to] : edges) os << " " << from << ">" << to;
    std::set<int> vehicles(g.vehicles.begin(), g.vehicles.end());
    for (int v : vehicles) os << " v" << v;
    os << "\n";
    for (int id : sf::FollowerIds(g)) followers.insert(id);
  }
  os << "followers=";
  for (int id : followers) os << " " << id;
  const sf::ConvexHullOptions& h = in.hull;
  os << "\ngamma=" << Num(h.gamma) << "\nstart_scales=" << ListText(h.start_scales) << "\ndelta1=" << Num(h.delta1)
     << "\ndelta2=" << Num(h.delta2) << "\ngain_cap_factor=" << Num(h.gain_cap_factor)
     << "\nlambda_box_abs=" << Num(h.lambda_box_abs) << "\nlambda_box_rel=" << Num(h.lambda_box_rel)
     << "\nt_max=" << h.t_max << "\nmax_halvings=" << h.max_halvings << "\nbmi_margin=" << Num(h.bmi_margin)
     << "\nrel_tol=" << Num(h.rel_tol) << "\n";
  return os.str();
}

std::string InputHash(const Ch5DesignInputs& inputs) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(Fnv1a64(CanonicalInputText(inputs))));
  return buf;
}

StoredCh5Design PackCh5Design(const Ch5DesignInputs& inputs, const sf::SwitchingTopology& topology,
                              const sf::QuadraticSwitchingDesign& quad, const sf::ConvexHullDesign* hull) {
  StoredCh5Design d;
  d.method = inputs.method;
  d.M = hull ? hull->M : 1;
  d.follower_ids = topology.follower_ids;
  d.c = quad.c;
  d.lambda_bar = topology.lambda_bar;
  d.Pa = quad.Pa;
  d.Qa = quad.Qa;
  if (hull) {
    d.K2 = hull->K2;
    d.P = hull->P;
    d.lambda = hull->lambda;
    d.certificate = hull->certificate;
    d.bmi_residual = hull->bmi_residual;
    d.bound = hull->bound;
    d.vc_x0 = hull->vc_x0;
    d.iterations = hull->iterations;
    d.solve_ms = hull->solve_ms;
  } else {
    d.K2 = quad.K2;
    d.certificate = quad.certificate;
    d.bound = inputs.x0.size() ? sf::QuadraticLyapunovValue(quad.Pa, inputs.x0) : 0.0;
    d.solve_ms = quad.solve_ms;
  }
  d.input_hash = InputHash(inputs);
  return d;
}

StoredCh5Design ComputeCh5Design(const Ch5DesignInputs& inputs) {
  if (inputs.method != "quad" && inputs.method != "hull")
    throw DesignStoreError("ComputeCh5Design: method '" + inputs.method + "' is not quad or hull");
  const sf::AugmentedModel model = sf::BuildAugmentedModel(inputs.A, inputs.B, inputs.F);
  const sf::SwitchingTopology topology = sf::BuildSwitchingTopology(inputs.graphs, inputs.graph_names);
  sf::QuadraticSwitchingOptions qo;
  qo.c_bar = inputs.c_bar;
  qo.c_min = inputs.c_min;
  qo.epsilon2 = inputs.epsilon2;
  qo.Q2 = inputs.Q2;
  const sf::QuadraticSwitchingDesign quad = sf::DesignQuadraticSwitching(model, topology, inputs.Q, qo);
  if (inputs.method == "quad") return PackCh5Design(inputs, topology, quad, nullptr);
  sf::ConvexHullOptions ho = inputs.hull;
  ho.M = inputs.M;
  const sf::ConvexHullDesign hull = sf::DesignConvexHull(model, topology, quad, inputs.x0, ho);
  return PackCh5Design(inputs, topology, quad, &hull);
}

void Save(const std::string& path, const StoredCh5Design& d) {
  if (d.K2.size() != d.follower_ids.size())
    throw DesignStoreError("Save " + path + ": " + std::to_string(d.K2.size()) + " gains for " +
                           std::to_string(d.follower_ids.size()) + " followers");
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["method"] = d.method;
  j["M"] = d.M;
  j["follower_ids"] = d.follower_ids;
  json K2 = json::object();
  for (size_t i = 0; i < d.K2.size(); ++i) K2[std::to_string(d.follower_ids[i])] = MatrixJson(d.K2[i]);
  j["K2"] = K2;
  j["c"] = MatrixJson(d.c);
  j["lambda_bar"] = d.lambda_bar;
  j["P_a"] = MatrixJson(d.Pa);
  j["Q_a"] = MatrixJson(d.Qa);
  j["P"] = json::array();
  for (const MatrixXd& P : d.P) j["P"].push_back(MatrixJson(P));
  j["lambda"] = json::array();
  for (const MatrixXd& L : d.lambda) j["lambda"].push_back(MatrixJson(L));
  j["certificate"] = {{"lyapunov_max_eig", d.certificate.lyapunov_max_eig},
                      {"closed_loop_max_real", d.certificate.closed_loop_max_real},
                      {"tolerance", d.certificate.tolerance},
                      {"certified", d.certificate.certified}};
  j["bmi_residual"] = d.bmi_residual;
  j["bound"] = d.bound;
  j["vc_x0"] = d.vc_x0;
  j["iterations"] = d.iterations;
  j["solve_ms"] = d.solve_ms;
  j["input_hash"] = d.input_hash;
  j["hash_algorithm"] = "FNV-1a 64 of the canonical input text (design_store.h)";
  RefuseToReplaceForeignFile(path);
  // A fresh temporary file (O_EXCL, never an existing file or a planted link), then an atomic rename.
  std::string tmp = path + ".XXXXXX";
  const int fd = mkstemp(tmp.data());
  if (fd < 0) throw DesignStoreError("Save: cannot create a temporary file next to " + path + ": " + std::strerror(errno));
  const std::string text = j.dump(2) + "\n";
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t w = write(fd, text.data() + written, text.size() - written);
    if (w <= 0) break;
    written += static_cast<size_t>(w);
  }
  const bool ok = written == text.size() && fchmod(fd, 0644) == 0 && close(fd) == 0;
  if (!ok) {
    if (written != text.size()) close(fd);
    std::remove(tmp.c_str());
    throw DesignStoreError("Save: writing " + tmp + " failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw DesignStoreError("Save: cannot rename " + tmp + " to " + path + ": " + ec.message());
  }
}

bool IsDesignFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) return false;
  const json j = json::parse(f, nullptr, /*allow_exceptions=*/false);
  return j.is_object() && j.contains("format") && j["format"].is_string() && j["format"].get<std::string>() == kFormat;
}

void RefuseToReplaceForeignFile(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::symlink_status(path, ec);
  if (ec || status.type() == std::filesystem::file_type::not_found) return;  // nothing there: free to write
  if (status.type() != std::filesystem::file_type::regular || !IsDesignFile(path))
    throw DesignStoreError("refusing to overwrite " + path + ": it exists and is not a " + kFormat +
                           " design file (its \"format\" field does not say so); remove it or choose another path");
}

StoredCh5Design LoadUnchecked(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw DesignStoreError("design file " + path + ": cannot be opened");
  std::stringstream text;
  text << f.rdbuf();
  return ParseDesignText(text.str(), path);
}

StoredCh5Design ParseDesignText(const std::string& text, const std::string& origin) {
  try {
    return Parse(origin, json::parse(text));
  } catch (const json::exception& e) {
    throw DesignStoreError("design file " + origin + ": malformed: " + e.what());
  }
}

StoredCh5Design Load(const std::string& path, const Ch5DesignInputs& expected_inputs) {
  StoredCh5Design d = LoadUnchecked(path);
  const std::string expected = InputHash(expected_inputs);
  if (d.input_hash != expected)
    throw DesignStoreError("design file " + path + " is stale: it was computed for inputs with hash " +
                           d.input_hash + ", the current inputs hash to " + expected +
                           " (recompute the design)");
  return d;
}

}  // namespace fdir::design_store
