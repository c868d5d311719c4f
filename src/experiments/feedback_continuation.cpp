#include "hopper/experiments/feedback_continuation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "hopper/common/errors.hpp"

namespace hopper {

namespace {

/// The field a controller parameter names (nullptr for a Table 1 name).
double* controller_field(FeedbackController& c, const std::string& name) {
  if (name == "u0") return &c.u0;
  if (name == "G_F") return &c.gain_force;
  if (name == "G_L") return &c.gain_length;
  if (name == "G_V") return &c.gain_velocity;
  if (name == "l_ref") return &c.l_ref;
  if (name == "delay") return &c.delay;
  if (name == "u_flight") return &c.u_flight;
  if (name == "tau_act") return &c.activation_dynamics.tau_act;
  if (name == "tau_deact") return &c.activation_dynamics.tau_deact;
  return nullptr;
}

bool is_table1_name(const std::string& name) {
  const auto& names = Parameters::names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

const std::vector<std::string>& feedback_parameter_names() {
  static const std::vector<std::string> names = {
      "u0", "G_F", "G_L", "G_V", "l_ref", "delay", "u_flight", "tau_act", "tau_deact"};
  return names;
}

double feedback_parameter(const SystemSpec& system, const FeedbackController& c,
                          const std::string& name) {
  FeedbackController copy = c;
  if (double* f = controller_field(copy, name)) return *f;
  if (is_table1_name(name)) return system.parameters.get(name);
  throw InputError("vary", "unknown parameter '" + name +
                               "' (a controller's: u0 G_F G_L G_V l_ref delay u_flight tau_act "
                               "tau_deact; or a Table 1 name: l0 m g Fmax lopt w vmax K N k mu)");
}

SimulationOptions FeedbackContinuationOptions::default_simulation() {
  SimulationOptions s;
  s.tolerances.abs_tol = 1e-13;
  s.tolerances.rel_tol = 1e-12;
  return s;
}

std::string FeedbackContinuationOptions::check() const {
  const auto& names = feedback_parameter_names();
  if (std::find(names.begin(), names.end(), parameter) == names.end() && !is_table1_name(parameter))
    return "unknown parameter '" + parameter + "'";
  if (!std::isfinite(from) || !std::isfinite(to) || !(from < to))
    return "the continuation range needs from < to";
  if (!(y_scale > 0) || !(a_scale > 0) || !(min_step > 0) || !(initial_step >= min_step) ||
      !(max_step >= initial_step))
    return "continuation steps need 0 < min_step <= initial_step <= max_step and positive scales";
  if (!(max_turn > 0 && max_turn < 1.5)) return "max_turn must lie in (0, 1.5) rad";
  if (max_steps < 1 || max_steps > 1000000) return "max_steps must lie in [1, 1e6]";
  if (max_corrector_iterations < 1 || max_corrector_iterations > 100)
    return "corrector iterations must lie in [1, 100]";
  if (!(residual_tolerance > 0) || !(fd_step_x > 0) || !(fd_step_p > 0))
    return "tolerances and difference steps must be positive";
  if (!(locate_tolerance > 0) || max_locate_iterations < 1 || max_locate_iterations > 1000)
    return "the location needs a positive tolerance and 1 to 1000 iterations";
  return {};
}

void FeedbackContinuationOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

std::string FeedbackContinuationResult::brief() const {
  if (!ok()) return "no continuation: " + message;
  int counts[3] = {0, 0, 0};
  for (const auto& b : bifurcations)
    ++counts[b.type == "fold" ? 0 : (b.type == "period_doubling" ? 1 : 2)];
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "%zu branch point(s), %d fold(s), %d period doubling(s), %d Neimark-Sacker "
                "point(s) in %s",
                points.size(), counts[0], counts[1], counts[2], parameter.c_str());
  std::string s = buf;
  for (const auto& b : bifurcations) {
    std::snprintf(buf, sizeof buf, "; %s at %s = %.7g (y = %.6f m)", b.type.c_str(),
                  parameter.c_str(), b.parameter, b.y);
    s += buf;
  }
  return s;
}

namespace {

using DVec = Eigen::VectorXd;
using DMat = Eigen::MatrixXd;

/// A point of the curve z = (x / scales, p / p_scale) with its unit tangent, the apex map's
/// Jacobian there and the period.
struct FeedbackNode {
  DVec z, t;
  DMat jacobian;
  double period = 0;
};

/// The three test functions at a Jacobian (NaN where one does not apply).
struct MapTestValues {
  double fold = NAN, flip = NAN, torus = NAN;
};
MapTestValues map_test_values(const DMat& J) {
  const auto n = J.rows();
  const DMat I = DMat::Identity(n, n);
  MapTestValues v;
  v.fold = (J - I).determinant();
  v.flip = (J + I).determinant();
  if (n == 2) v.torus = J.determinant() - 1;
  return v;
}
bool has_complex_pair(const DMat& J) {
  if (J.rows() != 2) return false;
  const double tr = J.trace(), det = J.determinant();
  return tr * tr - 4 * det < 0;
}

std::vector<std::complex<double>> jacobian_eigenvalues(const DMat& J) {
  const Eigen::EigenSolver<DMat> eig(J, false);
  std::vector<std::complex<double>> m;
  for (Eigen::Index i = 0; i < J.rows(); ++i) m.push_back(eig.eigenvalues()[i]);
  return m;
}
double largest_multiplier_modulus(const std::vector<std::complex<double>>& m) {
  double r = 0;
  for (const auto& x : m) r = std::max(r, std::abs(x));
  return r;
}

class FeedbackCurve {
 public:
  FeedbackCurve(const SystemSpec& system, const FeedbackController& c,
                const FeedbackContinuationOptions& o)
      : system_(system),
        c_(c),
        o_(o),
        n_(section_dimension(c)),
        ps_(o.to - o.from),
        controller_parameter_(controller_field(c_, o.parameter) != nullptr),
        model_(system.model()) {}

  int n() const { return n_; }
  double scale(int i) const { return i == 0 ? o_.y_scale : o_.a_scale; }
  double p(const DVec& z) const { return z[n_] * ps_; }
  double y(const DVec& z) const { return z[0] * o_.y_scale; }
  double a(const DVec& z) const { return n_ > 1 ? z[1] * o_.a_scale : 0.0; }
  double v_of(double p) const { return p / ps_; }
  long evaluations() const { return evals_; }
  /// l0 at parameter value p (it is the varied one when the continuation is in l0).
  double l0_at(double p) const { return o_.parameter == "l0" ? p : system_.parameters.l0; }

  DVec point(const FeedbackApex& x, double p) const {
    DVec z(n_ + 1);
    z[0] = x.y / o_.y_scale;
    if (n_ > 1) z[1] = x.a / o_.a_scale;
    z[n_] = v_of(p);
    return z;
  }

  /// The model and controller at parameter value p; false where either is invalid.
  bool at(double p, HopperModel& model, FeedbackController& c) const {
    c = c_;
    if (controller_parameter_) {
      *controller_field(c, o_.parameter) = p;
      model = model_;
    } else {
      SystemSpec s = system_;
      try {
        s.parameters.set(o_.parameter, p);
        s.parameters.validate();
      } catch (const InputError&) {
        return false;
      }
      model = s.model();
    }
    return c.check(model.params()).empty();
  }

  /// F(z) = (P(x; p) - x) / scales, or nothing where the map is not defined.
  std::optional<DVec> F(const DVec& z, FeedbackHop* hop = nullptr) {
    const double y0 = y(z), a0 = a(z);
    if (!std::isfinite(y0) || !(n_ == 1 || (a0 >= 0 && a0 <= 1))) return std::nullopt;
    HopperModel model = model_;
    FeedbackController c;
    if (!at(p(z), model, c)) return std::nullopt;
    if (!(y0 > model.params().l0)) return std::nullopt;
    ++evals_;
    const FeedbackHop h = feedback_apex_return(model, c, FeedbackApex{y0, a0}, o_.simulation);
    if (hop) *hop = h;
    if (!h.ok()) return std::nullopt;
    DVec f(n_);
    f[0] = (h.next.y - y0) / o_.y_scale;
    if (n_ > 1) f[1] = (h.next.a - a0) / o_.a_scale;
    return f;
  }

  /// dF/dz (n x (n + 1)) by central differences; one-sided in p at the edge of the
  /// parameter's admissible set (a delay of exactly kMaxNeuralDelay).
  std::optional<DMat> dF(const DVec& z) {
    DMat J(n_, n_ + 1);
    std::optional<DVec> centre;
    for (int k = 0; k <= n_; ++k) {
      const double h = k < n_ ? o_.fd_step_x / scale(k) : o_.fd_step_p;
      DVec zp = z, zm = z;
      zp[k] += h;
      zm[k] -= h;
      const auto fp = F(zp), fm = F(zm);
      if (fp && fm) {
        J.col(k) = (*fp - *fm) / (2 * h);
        continue;
      }
      if (k < n_ || (!fp && !fm)) return std::nullopt;
      if (!centre) centre = F(z);
      if (!centre) return std::nullopt;
      J.col(k) = fp ? (*fp - *centre) / h : (*centre - *fm) / h;
    }
    return J;
  }

  /// The unit tangent (kernel of dF), oriented along `ref`.
  bool tangent(FeedbackNode& node, const DVec& ref) {
    const auto J = dF(node.z);
    if (!J) return false;
    const Eigen::JacobiSVD<DMat> svd(*J, Eigen::ComputeFullV);
    DVec t = svd.matrixV().col(n_);
    if (!t.allFinite() || !(t.norm() > 0)) return false;
    t.normalize();
    if (t.dot(ref) < 0) t = -t;
    node.t = t;
    return true;
  }

  /// Newton from the predictor z0 on F = 0 and the hyperplane through z0 normal to t.
  std::optional<std::pair<DVec, int>> correct(const DVec& z0, const DVec& t) {
    DVec z = z0;
    for (int it = 1; it <= o_.max_corrector_iterations; ++it) {
      const auto f = F(z);
      const auto J = dF(z);
      if (!f || !J) return std::nullopt;
      DMat A(n_ + 1, n_ + 1);
      A.topRows(n_) = *J;
      A.row(n_) = t.transpose();
      DVec rhs(n_ + 1);
      rhs.head(n_) = -*f;
      rhs[n_] = -t.dot(z - z0);
      const DVec dz = A.fullPivLu().solve(rhs);
      if (!dz.allFinite()) return std::nullopt;
      z += dz;
      const double residual = (f->array() * scales().array()).abs().maxCoeff();
      if (residual <= o_.residual_tolerance && dz.lpNorm<Eigen::Infinity>() < 1e-8) {
        const auto f2 = F(z);
        if (!f2 || (f2->array() * scales().array()).abs().maxCoeff() > 10 * o_.residual_tolerance)
          return std::nullopt;
        return std::pair{z, it};
      }
    }
    return std::nullopt;
  }

  /// The apex map's Jacobian and the period at a point (variational with dynamics).
  bool linearise(FeedbackNode& node) {
    HopperModel model = model_;
    FeedbackController c;
    if (!at(p(node.z), model, c)) return false;
    const FeedbackApex x{y(node.z), a(node.z)};
    FeedbackHop hop;
    if (!F(node.z, &hop)) return false;
    node.period = hop.duration;
    FeedbackOrbitOptions fo;
    fo.simulation = o_.simulation;
    fo.fd_step = 1e-5;
    if (c.dynamics && variational_apex_jacobian(model, c, x, o_.simulation, node.jacobian))
      return true;
    return feedback_apex_jacobian(model, c, x, fo, node.jacobian);
  }

  FeedbackBranchPoint branch_point(const FeedbackNode& node) const {
    FeedbackBranchPoint b;
    b.parameter = p(node.z);
    b.y = y(node.z);
    b.a = a(node.z);
    b.multipliers = jacobian_eigenvalues(node.jacobian);
    b.abs_floquet = largest_multiplier_modulus(b.multipliers);
    b.period = node.period;
    b.stable = b.abs_floquet < 1.0 - 1e-6;
    return b;
  }

 private:
  DVec scales() const {
    DVec s(n_);
    s[0] = o_.y_scale;
    if (n_ > 1) s[1] = o_.a_scale;
    return s;
  }
  const SystemSpec& system_;
  FeedbackController c_;
  const FeedbackContinuationOptions& o_;
  int n_;
  double ps_;
  bool controller_parameter_;
  HopperModel model_;
  long evals_ = 0;
};

using TestFunction = double (*)(const MapTestValues&);
double fold_value(const MapTestValues& v) { return v.fold; }
double flip_value(const MapTestValues& v) { return v.flip; }
double torus_value(const MapTestValues& v) { return v.torus; }

/// Locates the zero of a test function between accepted nodes a and b (it changes sign), on the
/// hyperplanes normal to a's tangent.
std::optional<FeedbackBifurcation> locate_feedback_bifurcation(FeedbackCurve& curve,
                                                               const FeedbackContinuationOptions& o,
                                                               const FeedbackNode& a,
                                                               const FeedbackNode& b,
                                                               TestFunction phi, const char* type) {
  const double s_total = a.t.dot(b.z - a.z);
  auto at = [&](double s) -> std::optional<FeedbackNode> {
    const auto c = curve.correct(a.z + s * a.t, a.t);
    if (!c) return std::nullopt;
    FeedbackNode n;
    n.z = c->first;
    if (!curve.linearise(n)) return std::nullopt;
    return n;
  };
  double sa = 0, sb = s_total;
  double fa = phi(map_test_values(a.jacobian)), fb = phi(map_test_values(b.jacobian));
  FeedbackNode pa = a, pb = b;
  for (int it = 0; it < o.max_locate_iterations; ++it) {
    const double bracket = std::abs(curve.p(pa.z) - curve.p(pb.z));
    if ((bracket <= o.locate_tolerance && std::abs(sb - sa) < 1e-8) || fa == 0 || fb == 0) break;
    double s = sb - fb * (sb - sa) / (fb - fa);
    if (!(s > std::min(sa, sb) && s < std::max(sa, sb))) s = 0.5 * (sa + sb);
    auto c = at(s);
    if (!c) {
      s = 0.5 * (sa + sb);
      c = at(s);
      if (!c) break;
    }
    const double f = phi(map_test_values(c->jacobian));
    if (f * fb < 0) {
      sa = sb;
      fa = fb;
      pa = pb;
    } else {
      fa *= 0.5;  // Illinois: keeps the stale end from stalling the iteration
    }
    sb = s;
    fb = f;
    pb = *c;
  }
  const double bracket = std::abs(curve.p(pa.z) - curve.p(pb.z));
  if (bracket > o.locate_tolerance) return std::nullopt;
  const FeedbackNode& best = std::abs(fa) < std::abs(fb) ? pa : pb;
  FeedbackBifurcation bif;
  bif.type = type;
  bif.parameter = curve.p(best.z);
  bif.y = curve.y(best.z);
  bif.a = curve.a(best.z);
  bif.multipliers = jacobian_eigenvalues(best.jacobian);
  bif.bracket = bracket;
  return bif;
}

struct FeedbackTrace {
  std::vector<FeedbackNode> nodes;
  std::vector<FeedbackBifurcation> found;
  std::string end;
  int rejected = 0;
};

FeedbackTrace trace_feedback_branch(FeedbackCurve& curve, const FeedbackContinuationOptions& o,
                                    FeedbackNode cur, double dir, long& points) {
  FeedbackTrace tr;
  cur.t *= dir;
  double ds = o.initial_step;
  const double cos_max = std::cos(o.max_turn);
  const double v_lo = curve.v_of(o.from), v_hi = curve.v_of(o.to);
  const int n = curve.n();
  // The branch's point at the range end: Newton at the fixed parameter value from the last one.
  const auto end_at_range = [&](double v_end) {
    tr.end = "range";
    if (cur.z[n] == v_end) return;
    DVec z0 = cur.z, along_p = DVec::Zero(n + 1);
    z0[n] = v_end;
    along_p[n] = 1;
    if (const auto c = curve.correct(z0, along_p)) {
      FeedbackNode e;
      e.z = c->first;
      if (curve.tangent(e, cur.t) && curve.linearise(e)) tr.nodes.push_back(e);
    }
  };
  for (int step = 0;; ++step) {
    if (step >= o.max_steps) {
      tr.end = "step limit";
      return tr;
    }
    if (o.interrupt.requested()) {
      tr.end = "interrupted";
      return tr;
    }
    FeedbackNode next;
    int iters = 0;
    bool accepted = false;
    if (const auto c = curve.correct(cur.z + ds * cur.t, cur.t)) {
      next.z = c->first;
      iters = c->second;
      accepted =
          curve.tangent(next, cur.t) && curve.linearise(next) && next.t.dot(cur.t) >= cos_max;
    }
    if (!accepted) {
      // A predictor past the range end may leave the controller's admissible set (a delay
      // below kMinNeuralDelay): the branch ends at the range there.
      const double v_pred = cur.z[n] + ds * cur.t[n];
      if (v_pred < v_lo || v_pred > v_hi) {
        end_at_range(v_pred < v_lo ? v_lo : v_hi);
        return tr;
      }
      ++tr.rejected;
      ds *= 0.5;
      if (ds < o.min_step) {
        tr.end = "step size underflow";
        return tr;
      }
      continue;
    }
    const MapTestValues tc = map_test_values(cur.jacobian), tn = map_test_values(next.jacobian);
    const struct {
      TestFunction phi;
      const char* type;
    } tests[] = {
        {fold_value, "fold"}, {flip_value, "period_doubling"}, {torus_value, "neimark_sacker"}};
    for (const auto& test : tests) {
      const double fc = test.phi(tc), fn = test.phi(tn);
      if (!(fc * fn < 0)) continue;  // no sign change (or NaN: the test does not apply)
      // det(J) = 1 with two real multipliers is a neutral saddle, not a torus bifurcation.
      if (test.phi == torus_value &&
          !(has_complex_pair(cur.jacobian) || has_complex_pair(next.jacobian)))
        continue;
      auto bif = locate_feedback_bifurcation(curve, o, cur, next, test.phi, test.type);
      if (bif && bif->parameter >= o.from && bif->parameter <= o.to) tr.found.push_back(*bif);
    }
    if (next.z[n] < v_lo || next.z[n] > v_hi) {  // the branch leaves the range after cur
      end_at_range(next.z[n] < v_lo ? v_lo : v_hi);
      return tr;
    }
    tr.nodes.push_back(next);
    if (o.progress) o.progress(++points);
    if (curve.y(next.z) <= curve.l0_at(curve.p(next.z)) + o.min_rise) {
      tr.end = "touch-down limit";
      return tr;
    }
    if (curve.y(next.z) >= o.y_max) {
      tr.end = "height limit";
      return tr;
    }
    cur = next;
    if (iters <= 2)
      ds = std::min(1.5 * ds, o.max_step);
    else if (iters >= 5)
      ds = std::max(0.7 * ds, o.min_step);
  }
}

}  // namespace

FeedbackContinuationResult continue_feedback_orbit(const SystemSpec& system,
                                                   const FeedbackController& controller,
                                                   const FeedbackApex& start,
                                                   const FeedbackContinuationOptions& o) {
  o.validate();
  FeedbackContinuationResult res;
  res.parameter = o.parameter;
  res.base_value = feedback_parameter(system, controller, o.parameter);
  res.dimension = section_dimension(controller);
  if (res.base_value < o.from || res.base_value > o.to)
    throw InputError("from/to", "the base value " + o.parameter + " = " +
                                    std::to_string(res.base_value) +
                                    " lies outside the continuation range");
  FeedbackCurve curve(system, controller, o);
  for (double p : {o.from, o.to}) {
    HopperModel model = system.model();
    FeedbackController c;
    if (!curve.at(p, model, c))
      throw InputError("from/to", "at the range end " + o.parameter + " = " + std::to_string(p) +
                                      " the controller or the system is invalid");
  }
  FeedbackOrbitOptions fo;
  fo.simulation = o.simulation;
  const FeedbackOrbit orbit = find_feedback_orbit(system.model(), controller, start, fo);
  if (!orbit.ok()) {
    res.fail("no periodic orbit at the base value: " + orbit.message);
    return res;
  }
  FeedbackNode s;
  s.z = curve.point(orbit.apex, res.base_value);
  DVec towards_p = DVec::Zero(curve.n() + 1);
  towards_p[curve.n()] = 1;
  if (!curve.tangent(s, towards_p) || !curve.linearise(s)) {
    res.fail("no tangent or Jacobian at the starting orbit");
    return res;
  }
  long points = 0;
  const FeedbackTrace back = trace_feedback_branch(curve, o, s, -1.0, points);
  const FeedbackTrace ahead = trace_feedback_branch(curve, o, s, +1.0, points);
  res.rejected_steps = back.rejected + ahead.rejected;
  for (auto it = back.nodes.rbegin(); it != back.nodes.rend(); ++it)
    res.points.push_back(curve.branch_point(*it));
  res.points.push_back(curve.branch_point(s));
  for (const auto& n : ahead.nodes) res.points.push_back(curve.branch_point(n));
  for (auto it = back.found.rbegin(); it != back.found.rend(); ++it)
    res.bifurcations.push_back(*it);
  for (const auto& b : ahead.found) res.bifurcations.push_back(b);
  res.start_end = back.end;
  res.finish_end = ahead.end;
  res.apex_returns = curve.evaluations();
  if (o.interrupt.requested())
    res.fail("interrupted", Termination::interrupted);
  else
    res.termination = Termination::converged;
  return res;
}

}  // namespace hopper
