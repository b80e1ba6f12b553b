#include "fracpp/lti/fotf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "fracpp/common/interrupt.hpp"
#include "fracpp/common/validate.hpp"

namespace fracpp {

namespace {
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

bool same_exponent(double a, double b) {
  return std::abs(a - b) <= Fotf::exponent_tolerance * std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

// Sorts descending, merges equal exponents, drops zero coefficients (keeps "0 s^0" for zero).
FoPolynomial merge(std::vector<std::pair<double, double>> terms) {  // (exponent, coefficient)
  std::sort(terms.begin(), terms.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::vector<std::pair<double, double>> out;
  double scale = 0.0;
  for (const auto& t : terms) scale = std::max(scale, std::abs(t.second));
  for (const auto& t : terms) {
    if (!out.empty() && same_exponent(out.back().first, t.first)) {
      out.back().second += t.second;
    } else {
      out.push_back(t);
    }
  }
  // Cancellation residue below 1e-14 of the largest input coefficient counts as zero.
  std::vector<std::pair<double, double>> kept;
  for (const auto& t : out) {
    if (std::abs(t.second) > 1e-14 * scale) kept.push_back(t);
  }
  FoPolynomial p;
  if (kept.empty()) {
    p.coefficients = Eigen::VectorXd::Zero(1);
    p.exponents = Eigen::VectorXd::Zero(1);
    return p;
  }
  p.coefficients.resize(static_cast<Eigen::Index>(kept.size()));
  p.exponents.resize(static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) {
    p.exponents(static_cast<Eigen::Index>(i)) = kept[i].first == 0.0 ? 0.0 : kept[i].first;
    p.coefficients(static_cast<Eigen::Index>(i)) = kept[i].second;
  }
  return p;
}

std::vector<std::pair<double, double>> terms_of(const FoPolynomial& p) {
  std::vector<std::pair<double, double>> t;
  for (Eigen::Index i = 0; i < p.coefficients.size(); ++i) t.emplace_back(p.exponents(i), p.coefficients(i));
  return t;
}

// Delays produced by arithmetic (0.1 + 0.2 vs 0.3) count as equal within 1e-12 relative.
bool same_delay(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::max(a, b)); }

bool poly_is_zero(const FoPolynomial& p) { return p.coefficients.size() == 1 && p.coefficients(0) == 0.0; }

FoPolynomial poly_mul(const FoPolynomial& a, const FoPolynomial& b) {
  std::vector<std::pair<double, double>> t;
  for (Eigen::Index i = 0; i < a.coefficients.size(); ++i)
    for (Eigen::Index j = 0; j < b.coefficients.size(); ++j)
      t.emplace_back(a.exponents(i) + b.exponents(j), a.coefficients(i) * b.coefficients(j));
  return merge(std::move(t));
}

FoPolynomial poly_add(const FoPolynomial& a, const FoPolynomial& b, double sign_b = 1.0) {
  auto t = terms_of(a);
  for (Eigen::Index j = 0; j < b.coefficients.size(); ++j) t.emplace_back(b.exponents(j), sign_b * b.coefficients(j));
  return merge(std::move(t));
}

// s^a on the principal branch; 0^a = 0 for a > 0 and 1 for a = 0.
// Whole exponents up to this size are raised by repeated squaring (exact to rounding and several
// times faster than exp(a log s), the integer-order case of every python-control user).
constexpr double kMaxWholePower = 64.0;

template <class T>
T whole_power(T x, unsigned n) {
  T result = 1.0;
  while (n != 0) {
    if (n & 1u) result *= x;
    x *= x;
    n >>= 1u;
  }
  return result;
}

bool is_whole_power(double a) { return a == std::floor(a) && std::abs(a) <= kMaxWholePower; }

cd spow(cd s, double a) {
  if (a == 0.0) return 1.0;
  if (s == cd(0.0, 0.0)) return a > 0 ? cd(0.0, 0.0) : cd(std::numeric_limits<double>::infinity(), 0.0);
  if (is_whole_power(a)) {
    const cd m = whole_power(s, static_cast<unsigned>(std::abs(a)));
    return a > 0 ? m : 1.0 / m;
  }
  return std::exp(a * std::log(s));
}

// (jw)^a = w^a e^{j a pi/2}, w > 0; the phasor of a whole power is exactly 1, j, -1 or -j.
cd jw_power(double w, double a) {
  if (a == 0.0) return 1.0;
  if (is_whole_power(a)) {
    const auto n = static_cast<long>(a);
    const double m = a > 0 ? whole_power(w, static_cast<unsigned>(n)) : 1.0 / whole_power(w, static_cast<unsigned>(-n));
    switch (((n % 4) + 4) % 4) {
      case 0: return {m, 0.0};
      case 1: return {0.0, m};
      case 2: return {-m, 0.0};
      default: return {0.0, -m};
    }
  }
  return std::pow(w, a) * cd(std::cos(a * kPi / 2), std::sin(a * kPi / 2));
}

cd poly_eval(const FoPolynomial& p, cd s) {
  cd sum = 0.0;
  for (Eigen::Index i = 0; i < p.coefficients.size(); ++i) sum += p.coefficients(i) * spow(s, p.exponents(i));
  return sum;
}

// p(jw) with (jw)^a = w^a e^{j a pi/2} written out (exact on the axis).
cd poly_eval_jw(const FoPolynomial& p, double w) {
  cd sum = 0.0;
  for (Eigen::Index i = 0; i < p.coefficients.size(); ++i) sum += p.coefficients(i) * jw_power(w, p.exponents(i));
  return sum;
}

bool overflows(cd v) { return !std::isfinite(v.real()) || !std::isfinite(v.imag()) || v == cd(0.0, 0.0); }

// p(s) e^{-log_scale} with each term scaled by the largest term modulus, exp(log|c_i| + e_i log|s|
// - log_scale), for s != 0 where the plain sum overflows or underflows double although the
// quantity wanted (a ratio N/D, an argument) is representable: coefficients near 1e300, high
// powers at large |s|.
cd scaled_poly(const FoPolynomial& p, cd s, double& log_scale) {
  const double ls = std::log(std::abs(s));
  const cd unit = s / std::abs(s);
  log_scale = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < p.coefficients.size(); ++i)
    if (p.coefficients(i) != 0.0) log_scale = std::max(log_scale, std::log(std::abs(p.coefficients(i))) + p.exponents(i) * ls);
  cd sum = 0.0;
  for (Eigen::Index i = 0; i < p.coefficients.size(); ++i) {
    const double c = p.coefficients(i);
    if (c != 0.0) sum += std::copysign(std::exp(std::log(std::abs(c)) + p.exponents(i) * ls - log_scale), c) * spow(unit, p.exponents(i));
  }
  return sum;
}

// N(s) / D(s) from the values n, d, or from the scaled sums when either over- or underflowed.
cd ratio(const FoPolynomial& num, const FoPolynomial& den, cd s, cd n, cd d) {
  if (!(overflows(n) || overflows(d)) || s == cd(0.0, 0.0)) return n / d;
  double ln = 0.0, ld = 0.0;
  const cd a = scaled_poly(num, s, ln), b = scaled_poly(den, s, ld);
  return a / b * std::exp(ln - ld);
}

// arg p(jw) from its value v, or from the scaled sum when v over- or underflowed.
double arg_jw(const FoPolynomial& p, double w, cd v) {
  if (!overflows(v)) return std::arg(v);
  double ignored = 0.0;
  return std::arg(scaled_poly(p, cd(0.0, w), ignored));
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

std::string poly_string(const FoPolynomial& p) {
  std::string out;
  for (Eigen::Index i = 0; i < p.coefficients.size(); ++i) {
    double c = p.coefficients(i);
    const double e = p.exponents(i);
    if (i == 0) {
      if (c < 0) { out += "-"; c = -c; }
    } else {
      out += c < 0 ? " - " : " + ";
      c = std::abs(c);
    }
    if (e == 0.0) {
      out += fmt(c);
    } else {
      if (c != 1.0) out += fmt(c) + " ";
      out += e == 1.0 ? std::string("s") : "s^" + fmt(e);
    }
  }
  return out;
}

// Recursive-descent parser over the transfer-function grammar (see Fotf::parse).
class Parser {
 public:
  explicit Parser(const std::string& text) : text_(text) {}

  Fotf parse() {
    skip();
    if (pos_ >= text_.size()) fail(pos_, "empty expression");
    Fotf result = expr();
    skip();
    if (pos_ < text_.size()) fail(pos_, "unexpected " + quoted(pos_));
    return result;
  }

 private:
  // Positions and the caret count characters (UTF-8 code points), and the echo replaces control
  // bytes, so that the message is valid UTF-8 without NUL whatever the input (a lone byte of a
  // multi-byte character made Python's decoding of the message fail, a NUL truncated it).
  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    std::string echo;
    std::size_t column = 0;
    for (std::size_t i = 0; i < text_.size(); ++i) {
      const auto b = static_cast<unsigned char>(text_[i]);
      echo += b < 0x20 || b == 0x7f ? '?' : text_[i];
      if (i < at && (b & 0xC0) != 0x80) ++column;
    }
    throw std::invalid_argument("cannot parse transfer function: " + what + " at position " + std::to_string(column) +
                                "\n  " + echo + "\n  " + std::string(column, ' ') + "^");
  }
  // The character at `at` for a message: a whole UTF-8 sequence, or \xNN for a control byte.
  std::string quoted(std::size_t at) const {
    const auto b = static_cast<unsigned char>(text_[at]);
    if (b < 0x20 || b == 0x7f) {
      const char* hex = "0123456789abcdef";
      return std::string("'\\x") + hex[b >> 4] + hex[b & 15] + "'";
    }
    std::size_t end = at + 1;
    if (b >= 0xC0)
      while (end < text_.size() && (static_cast<unsigned char>(text_[end]) & 0xC0) == 0x80) ++end;
    return "'" + text_.substr(at, end - at) + "'";
  }
  void skip() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool peek(char c) {
    skip();
    return pos_ < text_.size() && text_[pos_] == c;
  }
  bool starts_primary() {
    skip();
    if (pos_ >= text_.size()) return false;
    const char c = text_[pos_];
    return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 's' || c == '(' ||
           text_.compare(pos_, 3, "exp") == 0;
  }
  template <class F>
  Fotf guarded(std::size_t at, F&& op) {
    try {
      return op();
    } catch (const std::exception& e) {
      fail(at, e.what());
    }
  }

  Fotf expr() {
    Fotf acc = term();
    for (;;) {
      if (peek('+')) {
        const std::size_t at = pos_++;
        Fotf rhs = term();
        acc = guarded(at, [&] { return acc + rhs; });
      } else if (peek('-')) {
        const std::size_t at = pos_++;
        Fotf rhs = term();
        acc = guarded(at, [&] { return acc - rhs; });
      } else {
        return acc;
      }
    }
  }

  Fotf term() {
    Fotf acc = unary();
    for (;;) {
      skip();
      if (pos_ + 1 < text_.size() && text_[pos_] == '*' && text_[pos_ + 1] == '*') return acc;  // handled in power
      if (peek('*')) {
        const std::size_t at = pos_++;
        Fotf rhs = unary();
        acc = guarded(at, [&] { return acc * rhs; });
      } else if (peek('/')) {
        const std::size_t at = pos_++;
        Fotf rhs = unary();
        acc = guarded(at, [&] { return acc / rhs; });
      } else if (starts_primary()) {  // implicit product: "2s", "2 exp(-s)"
        const std::size_t at = pos_;
        Fotf rhs = power();
        acc = guarded(at, [&] { return acc * rhs; });
      } else {
        return acc;
      }
    }
  }

  Fotf unary() {
    const Nested guard(*this, pos_);
    if (peek('-')) {
      ++pos_;
      return -unary();
    }
    if (peek('+')) {
      ++pos_;
      return unary();
    }
    return power();
  }

  Fotf power() {
    Fotf base = primary();
    skip();
    const std::size_t at = pos_;
    bool is_pow = false;
    if (pos_ < text_.size() && text_[pos_] == '^') {
      pos_ += 1;
      is_pow = true;
    } else if (pos_ + 1 < text_.size() && text_[pos_] == '*' && text_[pos_ + 1] == '*') {
      pos_ += 2;
      is_pow = true;
    }
    if (!is_pow) return base;
    skip();
    const std::size_t exp_at = pos_;
    Fotf e = unary_exponent();
    if (e.delay() != 0.0 || e.num_exponents()(0) != 0.0 || e.den_exponents()(0) != 0.0 ||
        e.num_coeffs().size() != 1 || e.den_coeffs().size() != 1) {
      fail(exp_at, "exponent must be a constant");
    }
    const double x = e.num_coeffs()(0) / e.den_coeffs()(0);
    return guarded(at, [&] { return base.pow(x); });
  }

  // Exponent: a signed primary (so s^-0.5 and s^(1/2) work, and s^2*x binds as (s^2)*x).
  Fotf unary_exponent() {
    const Nested guard(*this, pos_);
    if (peek('-')) {
      ++pos_;
      return -unary_exponent();
    }
    if (peek('+')) {
      ++pos_;
      return unary_exponent();
    }
    return primary();
  }

  Fotf primary() {
    skip();
    if (pos_ >= text_.size()) fail(pos_, "unexpected end of expression");
    const char c = text_[pos_];
    if (c == '(') {
      ++pos_;
      Fotf inner = expr();
      if (!peek(')')) {
        if (pos_ >= text_.size()) fail(pos_, "missing ')'");
        fail(pos_, "expected ')' but found " + quoted(pos_));
      }
      ++pos_;
      return inner;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    if (text_.compare(pos_, 3, "exp") == 0) {
      const std::size_t at = pos_;
      pos_ += 3;
      if (!peek('(')) fail(pos_, "expected '(' after exp");
      ++pos_;
      skip();
      const std::size_t arg_at = pos_;
      Fotf arg = expr();
      if (!peek(')')) fail(pos_, pos_ < text_.size() ? "expected ')' but found " + quoted(pos_)
                                                      : std::string("missing ')'"));
      ++pos_;
      return exp_of(arg, at, arg_at);
    }
    if (c == 's' && !(pos_ + 1 < text_.size() && std::isalpha(static_cast<unsigned char>(text_[pos_ + 1])))) {
      ++pos_;
      return Fotf::s();
    }
    fail(pos_, "unexpected " + quoted(pos_));
  }

  Fotf exp_of(const Fotf& arg, std::size_t at, std::size_t arg_at) {
    const bool monomial = arg.num_coeffs().size() == 1 && arg.den_coeffs().size() == 1 && arg.delay() == 0.0 &&
                          arg.den_exponents()(0) == 0.0;
    if (!monomial) fail(arg_at, "exp() argument must be -L*s with a constant L >= 0");
    const double k = arg.num_coeffs()(0) / arg.den_coeffs()(0);
    const double e = arg.num_exponents()(0);
    if (e == 0.0) return Fotf::constant(std::exp(k));
    if (e != 1.0) fail(arg_at, "exp() argument must be -L*s with a constant L >= 0");
    if (k > 0.0) fail(arg_at, "exp(+L s) with L > 0 is a prediction (non-causal); the delay must be >= 0");
    (void)at;
    return Fotf::constant(1.0).with_delay(-k);
  }

  Fotf number() {
    const std::size_t start = pos_;
    std::size_t i = pos_;
    auto digits = [&] {
      std::size_t n = 0;
      while (i < text_.size() && std::isdigit(static_cast<unsigned char>(text_[i]))) { ++i; ++n; }
      return n;
    };
    std::size_t n = digits();
    if (i < text_.size() && text_[i] == '.') {
      ++i;
      n += digits();
    }
    if (n == 0) fail(start, "malformed number");
    if (i < text_.size() && (text_[i] == 'e' || text_[i] == 'E') && text_.compare(i, 3, "exp") != 0) {
      std::size_t j = i + 1;
      if (j < text_.size() && (text_[j] == '+' || text_[j] == '-')) ++j;
      if (j >= text_.size() || !std::isdigit(static_cast<unsigned char>(text_[j]))) fail(j, "malformed exponent in number");
      i = j;
      digits();
    }
    const std::string digits_text = text_.substr(start, i - start);
    const double v = std::strtod(digits_text.c_str(), nullptr);  // inf on overflow, never throws
    if (!std::isfinite(v)) fail(start, "number out of range (beyond about 1.8e308)");
    pos_ = i;
    return Fotf::constant(v);
  }

  // Each nested parenthesis, exp( or unary sign recurses; the limit keeps the C++ stack safe.
  static constexpr int kMaxDepth = 200;
  struct Nested {
    Parser& p;
    Nested(Parser& parser, std::size_t at) : p(parser) {
      if (++p.depth_ > kMaxDepth) p.fail(at, "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
    }
    ~Nested() { --p.depth_; }
  };

  const std::string& text_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

void check_poly(const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::VectorXd>& e,
                const char* cname, const char* ename) {
  require_nonempty(static_cast<std::size_t>(c.size()), cname);
  if (c.size() != e.size()) {
    throw std::invalid_argument(std::string(cname) + " and " + ename + " must have the same length, got " +
                                std::to_string(c.size()) + " and " + std::to_string(e.size()));
  }
  require_all_finite(c.data(), c.data() + c.size(), cname);
  require_all_finite(e.data(), e.data() + e.size(), ename);
}

FoPolynomial from_arrays(const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::VectorXd>& e) {
  std::vector<std::pair<double, double>> t;
  for (Eigen::Index i = 0; i < c.size(); ++i) t.emplace_back(e(i), c(i));
  return merge(std::move(t));
}
}  // namespace

Fotf::Fotf(const Eigen::Ref<const Eigen::VectorXd>& num_coeffs, const Eigen::Ref<const Eigen::VectorXd>& num_exponents,
           const Eigen::Ref<const Eigen::VectorXd>& den_coeffs, const Eigen::Ref<const Eigen::VectorXd>& den_exponents,
           double delay) {
  check_poly(num_coeffs, num_exponents, "num_coeffs", "num_exponents");
  check_poly(den_coeffs, den_exponents, "den_coeffs", "den_exponents");
  require_finite(delay, "delay");
  if (delay < 0.0) throw std::invalid_argument("delay must be >= 0, got " + detail::format_double(delay));
  num_ = from_arrays(num_coeffs, num_exponents);
  den_ = from_arrays(den_coeffs, den_exponents);
  if (poly_is_zero(den_)) throw std::invalid_argument("denominator must not be identically zero");
  delay_ = delay;
  canonicalize();
}

Fotf::Fotf(FoPolynomial num, FoPolynomial den, double delay) : num_(std::move(num)), den_(std::move(den)), delay_(delay) {
  if (poly_is_zero(den_)) throw std::domain_error("denominator is identically zero (division by zero)");
  canonicalize();
}

// Shifts exponents so that the smallest one over num and den is 0 (cancels a common s^m, or
// clears negative exponents); a zero numerator becomes 0/1 without delay.
void Fotf::canonicalize() {
  for (const auto* p : {&num_, &den_}) {
    if (!p->coefficients.allFinite()) {
      throw std::domain_error("a coefficient overflowed to " + fmt(p->coefficients.cwiseAbs().maxCoeff()) +
                              " (|coefficients| must stay below about 1.8e308)");
    }
  }
  if (poly_is_zero(num_)) {
    den_.coefficients = Eigen::VectorXd::Ones(1);
    den_.exponents = Eigen::VectorXd::Zero(1);
    delay_ = 0.0;
    return;
  }
  const double m = std::min(num_.exponents.minCoeff(), den_.exponents.minCoeff());
  if (m != 0.0) {
    num_.exponents.array() -= m;
    den_.exponents.array() -= m;
    for (auto* p : {&num_, &den_})
      for (Eigen::Index i = 0; i < p->exponents.size(); ++i)
        if (std::abs(p->exponents(i)) <= exponent_tolerance) p->exponents(i) = 0.0;
  }
  const double top = std::max(num_.exponents.maxCoeff(), den_.exponents.maxCoeff());
  if (top > max_order) {
    throw std::domain_error("orders up to " + fmt(max_order) + " are supported (the root finders, inverse Laplace "
                            "transform and frequency responses are not accurate beyond), got s^" + fmt(top));
  }
}

Fotf Fotf::constant(double k) {
  require_finite(k, "gain");
  FoPolynomial n{Eigen::VectorXd::Constant(1, k), Eigen::VectorXd::Zero(1)};
  FoPolynomial d{Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1)};
  return Fotf(n, d, 0.0);
}

Fotf Fotf::s() {
  FoPolynomial n{Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1)};
  FoPolynomial d{Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1)};
  return Fotf(n, d, 0.0);
}

Fotf Fotf::parse(const std::string& text) { return Parser(text).parse(); }

Fotf Fotf::without_delay() const { return with_delay(0.0); }

Fotf Fotf::with_delay(double delay) const {
  require_finite(delay, "delay");
  if (delay < 0.0) throw std::invalid_argument("delay must be >= 0, got " + detail::format_double(delay));
  Fotf g = *this;
  g.delay_ = is_zero() ? 0.0 : delay;
  return g;
}

std::complex<double> Fotf::numerator(std::complex<double> s) const { return poly_eval(num_, s); }
std::complex<double> Fotf::denominator(std::complex<double> s) const { return poly_eval(den_, s); }

std::complex<double> Fotf::evaluate(std::complex<double> s) const {
  cd g;
  if (s.real() == 0.0 && s.imag() > 0.0) {
    g = ratio(num_, den_, s, poly_eval_jw(num_, s.imag()), poly_eval_jw(den_, s.imag()));
  } else {
    g = ratio(num_, den_, s, poly_eval(num_, s), poly_eval(den_, s));
  }
  if (delay_ != 0.0) g *= std::exp(-delay_ * s);
  return g;
}

Eigen::VectorXcd Fotf::evaluate(const Eigen::Ref<const Eigen::VectorXcd>& s) const {
  Eigen::VectorXcd out(s.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) out(i) = evaluate(s(i));
  return out;
}

bool Fotf::is_zero() const { return poly_is_zero(num_); }
bool Fotf::is_proper() const { return is_zero() || num_.exponents(0) <= den_.exponents(0) + exponent_tolerance; }
bool Fotf::is_strictly_proper() const { return is_zero() || num_.exponents(0) < den_.exponents(0) - exponent_tolerance; }
double Fotf::relative_order() const { return den_.exponents(0) - num_.exponents(0); }
double Fotf::high_frequency_gain() const { return num_.coefficients(0) / den_.coefficients(0); }

double Fotf::dc_gain() const {
  if (is_zero()) return 0.0;
  const Eigen::Index ni = num_.exponents.size() - 1, di = den_.exponents.size() - 1;
  const double bn = num_.exponents(ni), ad = den_.exponents(di);
  const double ratio = num_.coefficients(ni) / den_.coefficients(di);
  if (same_exponent(bn, ad)) return ratio;
  if (bn > ad) return 0.0;
  return std::copysign(std::numeric_limits<double>::infinity(), ratio);
}

Fotf Fotf::operator-() const {
  Fotf g = *this;
  g.num_.coefficients = -g.num_.coefficients;
  return g;
}

Fotf Fotf::operator+(const Fotf& o) const {
  if (is_zero()) return o;
  if (o.is_zero()) return *this;
  if (!same_delay(delay_, o.delay_)) {
    throw std::domain_error("cannot add transfer functions with different delays (" + fmt(delay_) + " and " +
                            fmt(o.delay_) + "): the sum is not a single-delay Fotf; keep the terms separate");
  }
  return Fotf(poly_add(poly_mul(num_, o.den_), poly_mul(o.num_, den_)), poly_mul(den_, o.den_), delay_);
}

Fotf Fotf::operator-(const Fotf& o) const { return *this + (-o); }

Fotf Fotf::operator*(const Fotf& o) const {
  return Fotf(poly_mul(num_, o.num_), poly_mul(den_, o.den_), delay_ + o.delay_);
}

Fotf Fotf::operator/(const Fotf& o) const {
  if (o.is_zero()) throw std::domain_error("division by a zero transfer function");
  const double d = delay_ - o.delay_;
  if (d < 0.0 && !is_zero()) {
    throw std::domain_error("quotient would have delay " + fmt(d) +
                            " < 0 (a prediction, non-causal): the divisor's delay exceeds the dividend's");
  }
  return Fotf(poly_mul(num_, o.den_), poly_mul(den_, o.num_), is_zero() ? 0.0 : d);
}

Fotf Fotf::pow(double x) const {
  require_finite(x, "exponent");
  const bool monomial = num_.coefficients.size() == 1 && den_.coefficients.size() == 1;
  if (x == std::round(x) && std::abs(x) <= 64) {
    const int n = static_cast<int>(std::abs(x));
    Fotf r = constant(1.0);
    for (int i = 0; i < n; ++i) r = r * *this;
    return x < 0 ? constant(1.0) / r : r;
  }
  if (!monomial) throw std::domain_error("a non-integer power is only defined here for monomials c*s^a (e.g. s^0.5)");
  const double c = num_.coefficients(0) / den_.coefficients(0);
  if (!(c > 0)) throw std::domain_error("a non-integer power of a monomial needs a positive coefficient");
  const double e = (num_.exponents(0) - den_.exponents(0)) * x;
  FoPolynomial n{Eigen::VectorXd::Constant(1, std::pow(c, x)), Eigen::VectorXd::Constant(1, std::max(e, 0.0))};
  FoPolynomial d{Eigen::VectorXd::Ones(1), Eigen::VectorXd::Constant(1, std::max(-e, 0.0))};
  return Fotf(n, d, delay_ * x);
}

std::string Fotf::to_string() const {
  std::string out = "(" + poly_string(num_) + ")";
  if (!(den_.coefficients.size() == 1 && den_.coefficients(0) == 1.0 && den_.exponents(0) == 0.0)) {
    out += " / (" + poly_string(den_) + ")";
  }
  if (delay_ != 0.0) out += " * exp(-" + fmt(delay_) + " s)";
  return out;
}

Fotf feedback(const Fotf& G, const Fotf& H, int sign) {
  if (sign != 1 && sign != -1) throw std::invalid_argument("sign must be -1 or +1, got " + std::to_string(sign));
  if (H.is_zero()) return G;
  if (G.is_zero()) return G;
  if (G.delay() + H.delay() != 0.0) {
    throw std::domain_error("feedback with a delay in the loop (L = " + fmt(G.delay() + H.delay()) +
                            ") gives a quasi-polynomial denominator D + N exp(-L s), not a Fotf");
  }
  // G / (1 - sign G H) = NG DH / (DG DH - sign NG NH)
  const Fotf g = G.without_delay(), h = H.without_delay();
  const Fotf ng(g.num_coeffs(), g.num_exponents(), Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
  const Fotf dg(g.den_coeffs(), g.den_exponents(), Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
  const Fotf nh(h.num_coeffs(), h.num_exponents(), Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
  const Fotf dh(h.den_coeffs(), h.den_exponents(), Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
  const Fotf num = ng * dh;
  const Fotf den = dg * dh - Fotf::constant(static_cast<double>(sign)) * ng * nh;
  return num / den;
}

Fotf series(const Fotf& a, const Fotf& b) { return a * b; }
Fotf parallel(const Fotf& a, const Fotf& b) { return a + b; }

namespace {
// Continuation of arg p(jw) between w0 and w1 (w1 > w0 > 0) starting from phase phi0 at w0.
// `value`, when given, receives p(j w1).
double continue_phase(const FoPolynomial& p, double w0, double phi0, double w1, int depth = 0, cd* value = nullptr) {
  const cd v1 = poly_eval_jw(p, w1);
  if (value != nullptr) *value = v1;
  double phi1 = arg_jw(p, w1, v1);
  phi1 += 2 * kPi * std::round((phi0 - phi1) / (2 * kPi));
  if (std::abs(phi1 - phi0) <= kPi / 8 || depth > 40) return phi1;
  const double wm = std::sqrt(w0 * w1);
  const double phim = continue_phase(p, w0, phi0, wm, depth + 1);
  return continue_phase(p, wm, phim, w1, depth + 1);
}

}  // namespace

// Frequency below which the lowest term exceeds the sum of the others by `factor`.
double low_dominance(const FoPolynomial& p, double factor) {
  const Eigen::Index n = p.coefficients.size();
  const double e0 = p.exponents(n - 1), c0 = std::abs(p.coefficients(n - 1));
  double w = 1.0;
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double r = c0 / (factor * static_cast<double>(n) * std::abs(p.coefficients(i)));
    w = std::min(w, std::pow(r, 1.0 / (p.exponents(i) - e0)));
  }
  return std::max(w, 1e-100);
}

// Frequency above which the highest term exceeds the sum of the others by `factor`.
double high_dominance(const FoPolynomial& p, double factor) {
  const Eigen::Index n = p.coefficients.size();
  double w = 1.0;
  for (Eigen::Index i = 1; i < n; ++i) {
    const double r = factor * static_cast<double>(n) * std::abs(p.coefficients(i)) / std::abs(p.coefficients(0));
    w = std::max(w, std::pow(r, 1.0 / (p.exponents(0) - p.exponents(i))));
  }
  return std::min(w, 1e100);
}

namespace {
// polynomial_phase, also storing p(j omega_k) in values(k) (the values the continuation computes
// anyway; 0 at omega = 0 is not stored).
Eigen::VectorXd phase_and_values(const FoPolynomial& p, const Eigen::Ref<const Eigen::VectorXd>& omega,
                                 Eigen::VectorXcd* values) {
  const Eigen::Index n = p.coefficients.size();
  const double e0 = p.exponents(n - 1), c0 = p.coefficients(n - 1);
  const double anchor_phase = (c0 < 0 ? kPi : 0.0) + e0 * kPi / 2;
  Eigen::VectorXd out(omega.size());
  std::vector<Eigen::Index> order(static_cast<std::size_t>(omega.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  if (!std::is_sorted(omega.data(), omega.data() + omega.size())) {  // a frequency grid usually is
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return omega(a) < omega(b); });
  }
  // Start where the lowest term dominates by 100x: there |arg p - anchor| < 0.01, so the branch is known.
  double w = std::min(low_dominance(p, 100.0), 1.0);
  double phi = arg_jw(p, w, poly_eval_jw(p, w));
  phi += 2 * kPi * std::round((anchor_phase - phi) / (2 * kPi));
  for (std::size_t i = 0; i < order.size(); ++i) {
    check_interrupt_every(i, 4096);
    const Eigen::Index k = order[i];
    const double wk = omega(k);
    if (wk <= 0.0) {
      out(k) = anchor_phase;
      continue;
    }
    if (wk < w) {  // below the anchor frequency: continue downwards from the anchor side
      double phi_down = anchor_phase;
      const cd v = poly_eval_jw(p, wk);
      if (values != nullptr) (*values)(k) = v;
      double ph = arg_jw(p, wk, v);
      ph += 2 * kPi * std::round((phi_down - ph) / (2 * kPi));
      out(k) = ph;
      continue;
    }
    // Log steps of at most 0.05 decade so fast phase changes between grid points are followed.
    cd v = 0.0;
    bool have_value = false;
    while (w < wk) {
      const double next = std::min(wk, w * 1.122);
      phi = continue_phase(p, w, phi, next, 0, &v);
      have_value = next == wk;
      w = next;
    }
    if (values != nullptr) (*values)(k) = have_value ? v : poly_eval_jw(p, wk);
    out(k) = phi;
  }
  return out;
}
}  // namespace

Eigen::VectorXd polynomial_phase(const FoPolynomial& p, const Eigen::Ref<const Eigen::VectorXd>& omega) {
  return phase_and_values(p, omega, nullptr);
}

FoFrequencyResponse frequency_response(const Fotf& G, const Eigen::Ref<const Eigen::VectorXd>& omega) {
  require_all_finite(omega.data(), omega.data() + omega.size(), "omega");
  for (Eigen::Index i = 0; i < omega.size(); ++i)
    if (omega(i) < 0) throw std::invalid_argument("omega must be >= 0, element " + std::to_string(i) + " is " + fmt(omega(i)));
  FoPolynomial num{G.num_coeffs(), G.num_exponents()}, den{G.den_coeffs(), G.den_exponents()};
  FoFrequencyResponse r;
  r.omega = omega;
  r.magnitude.resize(omega.size());
  if (G.is_zero()) {
    r.magnitude.setZero();
    r.phase = Eigen::VectorXd::Zero(omega.size());
    return r;
  }
  Eigen::VectorXcd vn(omega.size()), vd(omega.size());
  const Eigen::VectorXd pn = phase_and_values(num, omega, &vn), pd = phase_and_values(den, omega, &vd);
  r.phase = pn - pd - G.delay() * omega;
  for (Eigen::Index i = 0; i < omega.size(); ++i) {
    r.magnitude(i) = omega(i) == 0.0 ? std::abs(G.dc_gain()) : std::abs(ratio(num, den, cd(0.0, omega(i)), vn(i), vd(i)));
  }
  return r;
}

}  // namespace fracpp
