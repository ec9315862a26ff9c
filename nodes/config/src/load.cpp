#include "fcs/config/load.hpp"

#include "fcs/config/params.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <type_traits>
#include <utility>

namespace fcs::config {

namespace fs = std::filesystem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string message(const std::string& param, const std::string& file, const std::string& key,
                    const std::string& reason) {
  return (param.empty() ? "" : "--param " + param + ": ") + "config error: " + (file.empty() ? "" : file + ": ") +
         (key.empty() ? "" : key + ": ") + reason;
}

std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "(none)" : out;
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a sequence of " + std::to_string(n.size()) + " items";
    case YAML::NodeType::Map: return "a map";
    default: return "nothing";
  }
}

/// Numbers and booleans must be plain scalars: "5" (quoted) is a string.
bool plain(const YAML::Node& n) { return n.IsScalar() && n.Tag() != "!"; }

template <class T>
struct Decode {
  static constexpr const char* name = std::is_same_v<T, bool>            ? "a boolean (true or false)"
                                      : std::is_floating_point_v<T>      ? "a number"
                                      : std::is_unsigned_v<T>            ? "a non-negative integer"
                                                                         : "an integer";
  static bool decode(const YAML::Node& n, T& v) { return plain(n) && YAML::convert<T>::decode(n, v); }
};
template <>
struct Decode<std::string> {
  static constexpr const char* name = "a string";
  static bool decode(const YAML::Node& n, std::string& v) {
    if (!n.IsScalar()) return false;
    v = n.Scalar();
    return true;
  }
};

/// A node of a config file and where it is (file, dotted key path), for error messages,
/// and the file's name in configFiles() (for its declarations, params.hpp).
struct Value {
  YAML::Node node;
  std::string file, path, name;

  [[noreturn]] void fail(const std::string& reason) const { throw ConfigError(file, path, reason); }
  Value element(std::size_t i) const {
    const YAML::Node& n = node;
    return {n[i], file, path + "[" + std::to_string(i) + "]", name};
  }
};

/// The declared type of each T of read<T>.
template <class T>
constexpr ParamType kTypeOf = std::is_same_v<T, bool>     ? ParamType::kBool
                              : std::is_same_v<T, Vec3>   ? ParamType::kVec3
                              : std::is_same_v<T, double> ? ParamType::kNumber
                                                          : ParamType::kInteger;

/// The one typed read: `v` as a T (double, int, std::uint64_t, bool, std::string
/// or Vec3 = a sequence of 3 numbers), numbers within `range`.
template <class T>
T read(const Value& v, const Range& range = {}) {
  if constexpr (std::is_same_v<T, Vec3>) {
    if (!v.node.IsSequence() || v.node.size() != 3) v.fail("expected a sequence of 3 numbers, got " + describe(v.node));
    return Vec3(read<double>(v.element(0), range), read<double>(v.element(1), range),
                read<double>(v.element(2), range));
  } else {
    T out{};
    if (!Decode<T>::decode(v.node, out)) v.fail(std::string("expected ") + Decode<T>::name + ", got " + describe(v.node));
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      const double d = static_cast<double>(out);
      if (!range.contains(d)) v.fail("must be in " + range.str() + ", got " + num(d));
    }
    return out;
  }
}

/// A map node whose keys are all required. Every key read is remembered as
/// allowed; finish() then rejects any other (or a repeated) key.
class Map {
 public:
  explicit Map(Value v) : v_(std::move(v)) {
    if (!v_.node.IsMap()) v_.fail("expected a map, got " + describe(v_.node));
  }

  Value at(const std::string& key) {
    keys_.push_back(key);
    const YAML::Node& n = v_.node;  // const lookup: does not insert the key
    Value child{n[key], v_.file, join(key), v_.name};
    if (!child.node.IsDefined()) child.fail("missing required key");
    return child;
  }
  template <class T>
  T get(const std::string& key, const Range& range = {}) {
    return read<T>(at(key), range);
  }
  /// A declared key (params.hpp): its type and range are the declaration's; `above`
  /// replaces the declared lower bound by an open one (a cross-key range: V_max > V_min).
  template <class T>
  T param(const std::string& key, std::optional<double> above = std::nullopt) {
    const ParamDecl& d = declared(key);
    if (d.type != kTypeOf<T>) throw std::logic_error("config: " + v_.name + "." + join(key) + " read as another type");
    Range range = d.range;
    if (above) range = {*above, range.hi, true, range.hi_open};
    return get<T>(key, range);
  }
  /// Index of a declared choice's value in its choices.
  int choice(const std::string& key) { return choice(key, declared(key).choices); }
  Map map(const std::string& key) { return Map(at(key)); }
  /// Index of the string value in `options`.
  int choice(const std::string& key, const std::vector<std::string>& options) {
    const std::string s = get<std::string>(key);
    const auto it = std::find(options.begin(), options.end(), s);
    if (it == options.end()) fail(key, "must be one of " + joined(options) + ", got '" + s + "'");
    return static_cast<int>(it - options.begin());
  }

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw ConfigError(v_.file, join(key), reason);
  }
  void finish() const {
    std::vector<std::string> present;
    for (const auto& kv : v_.node) {
      const std::string key = kv.first.Scalar();
      if (std::find(keys_.begin(), keys_.end(), key) == keys_.end())
        fail(key, "unknown key; allowed keys: " + joined(keys_));
      if (std::find(present.begin(), present.end(), key) != present.end()) fail(key, "duplicate key");
      present.push_back(key);
    }
  }

 private:
  std::string join(const std::string& key) const { return v_.path.empty() ? key : v_.path + "." + key; }
  /// A key the loader reads as declared must be declared: no check without its declaration.
  const ParamDecl& declared(const std::string& key) const {
    const ParamDecl* d = findParam(v_.name, join(key));
    if (!d) throw std::logic_error("config: " + v_.name + "." + join(key) + " is not declared (params.hpp)");
    return *d;
  }

  Value v_;
  std::vector<std::string> keys_;
};

/// A --param override of one key of one file.
struct Override {
  std::string text;  ///< as given: FILE.KEY=VALUE
  std::string file;  ///< a name of configFiles()
  std::string key;   ///< dotted path
  std::string value; ///< YAML text
};

std::string yamlProblem(const YAML::Exception& e, const std::string& where) {
  if (e.mark.is_null()) return "YAML error" + where + ": " + e.msg;
  return "YAML syntax error" + where + " at line " + std::to_string(e.mark.line + 1) + ", column " +
         std::to_string(e.mark.column + 1) + ": " + e.msg;
}

/// Replaces the key of `o` in `root` by its value. The key must be there: the file's own
/// keys are the allowed ones (a valid file has every key).
void apply(YAML::Node root, const std::string& name, const Override& o) {
  YAML::Node node = root;
  std::string path;
  for (std::size_t from = 0;;) {
    const std::size_t dot = o.key.find('.', from);
    const std::string part = o.key.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    const std::string parent = path;
    path += (path.empty() ? "" : ".") + part;
    if (!node.IsMap()) throw ConfigError(name, parent, "not a map, has no key '" + part + "'", o.text);
    const YAML::Node& lookup = node;  // const lookup: does not insert the key
    if (!lookup[part].IsDefined()) {
      std::vector<std::string> keys;
      for (const auto& kv : lookup) keys.push_back(kv.first.Scalar());
      throw ConfigError(name, path, "unknown key; allowed keys: " + joined(keys), o.text);
    }
    if (dot == std::string::npos) {
      try {
        node[part] = YAML::Load(o.value);
      } catch (const YAML::Exception& e) {
        throw ConfigError(name, path, yamlProblem(e, " in the value"), o.text);
      }
      return;
    }
    node.reset(node[part]);  // rebinds: "=" would overwrite the tree
    from = dot + 1;
  }
}

/// The file of configFiles() `name`, parsed, with the overrides of it applied.
Map openFile(const fs::path& file, const std::string& name_in_dir, const std::vector<Override>& overrides = {}) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!fs::is_regular_file(file) || !in) throw ConfigError(name, "", "cannot open file (missing or unreadable)");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, "", yamlProblem(e, ""));
  }
  for (const Override& o : overrides) apply(root, name, o);
  return Map(Value{root, name, "", name_in_dir});
}

/// deg -> rad; .inf (no limit) becomes the core's "unlimited" value.
Vec3 limitRad(const Vec3& deg, const Vec3& unlimited) {
  Vec3 rad;
  for (int i = 0; i < 3; ++i) rad[i] = std::isinf(deg[i]) ? unlimited[i] : deg2rad(deg[i]);
  return rad;
}

void readPlant(Map m, PlantConfig& p) {
  p.Ts_s = m.param<double>("sample_period_s");
  p.substeps = m.param<int>("rk4_substeps");
  Map u = m.map("uncertainty");
  p.scale = {1 + u.param<double>("CL"), 1 + u.param<double>("CD"), 1 + u.param<double>("CY"),
             1 + u.param<double>("Cl"), 1 + u.param<double>("Cm"), 1 + u.param<double>("Cn")};
  u.finish();
  Map d = m.map("disturbance");
  p.disturbance.d1_radps = d.param<Vec3>("d1_radps");
  d.finish();
  m.finish();
}

ActuatorConfig readActuators(Map m) {
  ActuatorConfig a;
  a.wn_radps = m.param<double>("wn_radps");
  a.zeta = m.param<double>("zeta");
  a.position_limit_rad = deg2rad(m.param<double>("position_limit_deg"));
  a.rate_limit_radps = deg2rad(m.param<double>("rate_limit_degps"));
  a.bias_rad = deg2rad(m.param<double>("bias_deg"));
  m.finish();
  return a;
}

/// Channel names of a fault's "channels" list, in ch::Index order.
const std::vector<std::string>& faultChannelNames() {
  static const std::vector<std::string> names = {"alpha", "beta",  "p", "q", "r",       "phi",    "theta",
                                                 "psi",   "V",     "h", "servo_a", "servo_e", "servo_r"};
  return names;
}

/// One entry of noise.yaml "faults" (sensor_faults.hpp). Keys: kind, channels,
/// start_s, end_s, and those of the kind: dropout probability + burst_samples,
/// spike probability + magnitude, bias magnitude, drift magnitude (per second),
/// noise magnitude (std, >= 0), delay delay_samples, stuck none.
/// magnitude is in the channels' file units (deg, deg/s, m/s, m).
SensorFault readFault(Map m, int max_delay_samples) {
  SensorFault f;
  f.kind = static_cast<FaultKind>(m.choice("kind", {"dropout", "stuck", "spike", "delay", "bias", "drift", "noise"}));
  const Value channels = m.at("channels");
  if (!channels.node.IsSequence() || channels.node.size() == 0)
    channels.fail("expected a non-empty sequence of channel names (" + joined(faultChannelNames()) + "), got " +
                  describe(channels.node));
  bool si_units = false, degree_units = false;
  for (std::size_t i = 0; i < channels.node.size(); ++i) {
    const Value c = channels.element(i);
    const std::string name = read<std::string>(c);
    const auto& names = faultChannelNames();
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) c.fail("unknown channel '" + name + "'; allowed: " + joined(names));
    const int index = static_cast<int>(it - names.begin());
    f.channels |= 1u << index;
    (index == ch::kV || index == ch::kH ? si_units : degree_units) = true;
  }
  f.start_s = m.get<double>("start_s", closed(0, 86400));
  f.end_s = m.get<double>("end_s", leftOpen(f.start_s, kInf));
  if (std::isinf(f.end_s)) f.end_s = kInf;
  if (f.kind == FaultKind::kDropout || f.kind == FaultKind::kSpike)
    f.probability = m.get<double>("probability", closed(0, 1));
  if (f.kind == FaultKind::kDropout) f.burst_samples = m.get<int>("burst_samples", closed(1, 100000));
  if (f.kind == FaultKind::kSpike || f.kind == FaultKind::kBias || f.kind == FaultKind::kDrift ||
      f.kind == FaultKind::kNoise) {
    if (si_units && degree_units)
      m.fail("magnitude", "the channels of one fault must share a unit: angles and rates (deg, deg/s) or V and h "
                          "(m/s, m); split the fault in two");
    const double v = m.get<double>("magnitude", f.kind == FaultKind::kNoise ? closed(0, 1e4) : closed(-1e4, 1e4));
    f.magnitude = degree_units ? deg2rad(v) : v;
  }
  if (f.kind == FaultKind::kDelay)
    f.delay_samples = m.get<int>("delay_samples", closed(1, max_delay_samples));
  m.finish();
  return f;
}

NoiseConfig readNoise(Map m) {
  struct Channel {
    const char* key;
    bool degrees;  ///< written in deg or deg/s: the core takes rad
  };
  // Order of ch::Index.
  static const Channel kChannels[ch::kCount] = {
      {"alpha_deg", true}, {"beta_deg", true},  {"p_degps", true},     {"q_degps", true},     {"r_degps", true},
      {"phi_deg", true},   {"theta_deg", true}, {"psi_deg", true},     {"V_mps", false},      {"h_m", false},
      {"servo_a_deg", true}, {"servo_e_deg", true}, {"servo_r_deg", true}};
  NoiseConfig n;
  n.switch_on_s = m.param<double>("switch_on_s");
  for (const bool is_sigma : {true, false}) {
    Map group = m.map(is_sigma ? "sigma" : "bias");
    for (int i = 0; i < ch::kCount; ++i) {
      const Channel& c = kChannels[i];
      const double v = group.param<double>(c.key);
      (is_sigma ? n.sigma : n.bias)[i] = c.degrees ? deg2rad(v) : v;
    }
    group.finish();
  }
  n.delay_samples = m.param<int>("delay_samples");
  n.seed = m.param<std::uint64_t>("seed");
  const Value faults = m.at("faults");
  if (!faults.node.IsSequence()) faults.fail("expected a sequence of faults (or []), got " + describe(faults.node));
  if (faults.node.size() > static_cast<std::size_t>(FaultTable::kSlots))
    faults.fail("at most " + std::to_string(FaultTable::kSlots) + " faults allowed, got " +
                std::to_string(faults.node.size()));
  for (std::size_t i = 0; i < faults.node.size(); ++i) {
    const auto slot = static_cast<std::size_t>(i);
    n.faults.fault[slot] = readFault(Map(faults.element(i)), NoiseInjector::kMaxDelay - n.delay_samples);
    n.faults.used[slot] = true;
  }
  m.finish();
  return n;
}

EkfConfig readEkf(Map m, double Ts_s) {
  EkfConfig e;
  e.Ts_s = Ts_s;
  const char* const kSigma[5] = {"sigma_alpha_deg", "sigma_beta_deg", "sigma_p_degps", "sigma_q_degps",
                                 "sigma_r_degps"};
  for (int i = 0; i < 5; ++i) e.sigma_meas[i] = deg2rad(m.param<double>(kSigma[i]));
  e.qx_factor = m.param<double>("qx_factor");
  e.qu_sigma_rad = deg2rad(m.param<double>("qu_sigma_deg"));
  e.joseph_form = m.param<bool>("joseph_form");
  e.nis_gate = m.param<double>("nis_gate");
  e.nis_reset_after = m.param<int>("nis_reset_after");
  e.max_predict_s = m.param<double>("max_predict_s");
  e.augment = m.choice("augment") == 0 ? EkfAugment::kNone : EkfAugment::kBias;
  Map b = m.map("bias");
  e.bias_qx_factor = b.param<double>("qx_factor");
  e.sigma_attitude_rad = deg2rad(b.param<double>("sigma_attitude_deg"));
  e.sigma_h_m = b.param<double>("sigma_h_m");
  e.model_error_walk_radps = deg2rad(b.param<double>("model_error_walk_degps"));
  e.model_error_walk_radps2 = deg2rad(b.param<double>("model_error_walk_degps2"));
  e.bias_walk = deg2rad(b.param<double>("bias_walk_deg"));
  e.bias_sigma0 = deg2rad(b.param<double>("bias_sigma0_deg"));
  b.finish();
  m.finish();
  return e;
}

CommandFilterConfig readFilter(Map m, const char* magnitude_key, const char* rate_key, const char* accel_key) {
  CommandFilterConfig f;
  f.wn_radps = m.param<double>("wn_radps");
  f.zeta = m.param<double>("zeta");
  f.magnitude_limit = limitRad(m.param<Vec3>(magnitude_key), CommandFilterConfig{}.magnitude_limit);
  f.rate_limit = limitRad(m.param<Vec3>(rate_key), CommandFilterConfig{}.rate_limit);
  f.accel_limit = limitRad(m.param<Vec3>(accel_key), CommandFilterConfig{}.accel_limit);
  m.finish();
  return f;
}

DtibsConfig readController(Map m, double Ts_s, ControllerFeed& feed) {
  DtibsConfig c;
  c.Ts_s = Ts_s;
  c.c1 = m.param<double>("c1");
  c.c2 = m.param<double>("c2");
  c.g2bar = m.param<Vec3>("g2bar_radps2_per_rad");
  for (int i = 0; i < 3; ++i)
    if (c.g2bar[i] == 0.0)
      m.fail("g2bar_radps2_per_rad[" + std::to_string(i) + "]", "must be nonzero (the controller inverts g2bar)");
  c.filter1 = readFilter(m.map("filter1"), "magnitude_limit_deg", "rate_limit_degps", "accel_limit_degps2");
  c.filter2 = readFilter(m.map("filter2"), "magnitude_limit_degps", "rate_limit_degps2", "accel_limit_degps3");
  Map r = m.map("robust");
  c.lambda1 = r.param<Vec3>("lambda1_per_sample");
  c.lambda2 = r.param<Vec3>("lambda2_per_sample");
  c.zeta1_limit_rad = r.param<Vec3>("zeta1_limit_rad");
  c.zeta2_limit_radps = r.param<Vec3>("zeta2_limit_radps");
  r.finish();
  Map fil = m.map("fil");
  c.fil_gain = fil.param<double>("gain");
  c.fil_alpha = fil.param<double>("alpha");
  fil.finish();
  c.surface_limit_rad = deg2rad(m.param<double>("surface_limit_deg"));
  feed = m.choice("feed") == 0 ? ControllerFeed::kEkf : ControllerFeed::kRaw;
  m.finish();
  return c;
}

void readFailsafe(Map m, ValidationConfig& v, FailsafeConfig& f) {
  Map val = m.map("validation");
  v.alpha_beta_max_rad = deg2rad(val.param<double>("alpha_beta_max_deg"));
  v.rate_max_radps = val.param<double>("rate_max_radps");
  v.phi_max_rad = deg2rad(val.param<double>("phi_max_deg"));
  v.theta_max_rad = deg2rad(val.param<double>("theta_max_deg"));
  v.V_min_mps = val.param<double>("V_min_mps");
  v.V_max_mps = val.param<double>("V_max_mps", v.V_min_mps);
  v.h_min_m = val.param<double>("h_min_m");
  v.h_max_m = val.param<double>("h_max_m", v.h_min_m);
  v.surface_max_rad = deg2rad(val.param<double>("surface_max_deg"));
  v.thrust_max_N = val.param<double>("thrust_max_N");
  v.max_future_s = val.param<double>("max_future_s");
  v.max_age_s = val.param<double>("max_age_s");
  val.finish();
  Map st = m.map("staleness");
  f.measurement_max_age_s = st.param<double>("measurement_max_age_s");
  f.estimate_max_age_s = st.param<double>("estimate_max_age_s");
  f.reference_max_age_s = st.param<double>("reference_max_age_s");
  f.command_max_age_s = st.param<double>("command_max_age_s");
  f.recover_s = st.param<double>("recover_s");
  st.finish();
  Map act = m.map("actuators");
  f.hold_s = act.param<double>("hold_s");
  f.ramp_rate_radps = deg2rad(act.param<double>("ramp_rate_degps"));
  act.finish();
  Map fdi = m.map("fdi");
  FdiConfig& d = f.fdi;
  d.enabled = fdi.param<bool>("enabled");
  d.cusum_slack = fdi.param<double>("cusum_slack");
  d.cusum_threshold = fdi.param<double>("cusum_threshold");
  d.chi2_window_s = fdi.param<double>("chi2_window_s");
  d.chi2_threshold = fdi.param<double>("chi2_threshold");
  d.clip_sigma = fdi.param<double>("clip_sigma");
  d.stuck_samples = fdi.param<int>("stuck_samples");
  d.stuck_live_fraction = fdi.param<double>("stuck_live_fraction");
  d.delay_window_s = fdi.param<double>("delay_window_s");
  d.delay_threshold = fdi.param<double>("delay_threshold");
  d.recover_s = fdi.param<double>("recover_s");
  d.recover_fraction = fdi.param<double>("recover_fraction");
  fdi.finish();
  m.finish();
}

AirframeConfig readAirframe(Map m) {
  AirframeConfig a;
  Map geo = m.map("geometry");
  a.b_m = geo.param<double>("b_m");
  a.S_m2 = geo.param<double>("S_m2");
  a.cbar_m = geo.param<double>("cbar_m");
  geo.finish();
  a.mass_kg = m.param<double>("mass_kg");
  Map in = m.map("inertia");
  a.Ixx_kgm2 = in.param<double>("Ixx_kgm2");
  a.Iyy_kgm2 = in.param<double>("Iyy_kgm2");
  a.Izz_kgm2 = in.param<double>("Izz_kgm2");
  a.Ixz_kgm2 = in.param<double>("Ixz_kgm2");
  // J = [[Ixx,0,-Ixz],[0,Iyy,0],[-Ixz,0,Izz]] is positive definite iff (with Ixx, Iyy, Izz > 0) Ixz^2 < Ixx Izz.
  if (!(a.Ixz_kgm2 * a.Ixz_kgm2 < a.Ixx_kgm2 * a.Izz_kgm2))
    in.fail("Ixz_kgm2", "inertia matrix must be positive definite: need Ixz^2 < Ixx*Izz = " +
                            num(a.Ixx_kgm2 * a.Izz_kgm2) + ", got Ixz^2 = " + num(a.Ixz_kgm2 * a.Ixz_kgm2));
  in.finish();
  Map atm = m.map("atmosphere");
  a.rho_kgm3 = atm.param<double>("rho_kgm3");
  a.g_mps2 = atm.param<double>("g_mps2");
  atm.finish();
  a.aero_ref_x_m = m.param<double>("aero_ref_x_m");

  Map aero = m.map("aero");
  AeroCoefficients& c = a.aero;
  c.CL0 = aero.param<double>("CL0");
  c.CLa = aero.param<double>("CLa");
  c.CLq = aero.param<double>("CLq");
  c.CLde = aero.param<double>("CLde");
  c.CD_vis = aero.param<double>("CD_vis");
  c.oswald_e = aero.param<double>("oswald_e");
  c.CL_minD = aero.param<double>("CL_minD");
  c.CDde = aero.param<double>("CDde");
  c.CDda = aero.param<double>("CDda");
  c.CDdr = aero.param<double>("CDdr");
  c.CYb = aero.param<double>("CYb");
  c.CYp = aero.param<double>("CYp");
  c.CYr = aero.param<double>("CYr");
  c.CYda = aero.param<double>("CYda");
  c.CYdr = aero.param<double>("CYdr");
  c.Clb = aero.param<double>("Clb");
  c.Clp = aero.param<double>("Clp");
  c.Clr = aero.param<double>("Clr");
  c.Clda = aero.param<double>("Clda");
  c.Cldr = aero.param<double>("Cldr");
  c.Cm0 = aero.param<double>("Cm0");
  c.Cma = aero.param<double>("Cma");
  c.Cmq = aero.param<double>("Cmq");
  c.Cmde = aero.param<double>("Cmde");
  c.Cnb = aero.param<double>("Cnb");
  c.Cnp = aero.param<double>("Cnp");
  c.Cnr = aero.param<double>("Cnr");
  c.Cnda = aero.param<double>("Cnda");
  c.Cndr = aero.param<double>("Cndr");
  aero.finish();
  m.finish();
  return a;
}

ScenarioConfig readScenario(Map m) {
  ScenarioConfig s;
  s.duration_s = m.param<double>("duration_s");
  Map trim = m.map("trim");
  s.trim.V_mps = trim.param<double>("V_mps");
  s.trim.h_m = trim.param<double>("h_m");
  trim.finish();
  const Value steps = m.at("steps");
  if (!steps.node.IsSequence()) steps.fail("expected a sequence of steps, got " + describe(steps.node));
  if (steps.node.size() > static_cast<std::size_t>(ScenarioConfig::kMaxSteps))
    steps.fail("at most " + std::to_string(ScenarioConfig::kMaxSteps) + " steps allowed, got " +
               std::to_string(steps.node.size()));
  for (std::size_t i = 0; i < steps.node.size(); ++i) {
    Map step(steps.element(i));
    const double t_s = step.get<double>("t_s", closed(0, s.duration_s));
    const int channel = step.choice("channel", {"phi", "alpha", "beta"});  // = att::Index
    const double delta_rad = deg2rad(step.get<double>("delta_deg", closed(-180, 180)));
    step.finish();
    s.addStep(t_s, channel, delta_rad);
  }
  m.finish();
  return s;
}

/// FILE.KEY.PATH=VALUE, FILE one of `files`.
Override parseOverride(const std::string& text, const std::vector<std::string>& files) {
  const std::size_t eq = text.find('=');
  const std::size_t dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 >= eq)
    throw ConfigError("", "", "expected FILE.KEY=VALUE (e.g. controller.c1=0.97, controller.filter1.wn_radps=6)",
                      text);
  Override o{text, text.substr(0, dot), text.substr(dot + 1, eq - dot - 1), text.substr(eq + 1)};
  if (std::find(files.begin(), files.end(), o.file) == files.end()) {
    const auto& all = configFiles();
    const bool known = std::find(all.begin(), all.end(), o.file) != all.end();
    throw ConfigError("", "", (known ? "a file this node does not load: " + o.file
                                     : "unknown config file '" + o.file + "'") +
                                  "; allowed: " + joined(files), text);
  }
  return o;
}

/// Was the value at `key` of `file` made by `o`? (The key itself or a part of it: "c1", "g2bar[1]".)
bool madeBy(const Override& o, const std::string& file, const std::string& key, const fs::path& path) {
  if (path.string() != file || key.compare(0, o.key.size(), o.key) != 0) return false;
  return key.size() == o.key.size() || key[o.key.size()] == '.' || key[o.key.size()] == '[';
}

}  // namespace

ConfigError::ConfigError(const std::string& file_path, const std::string& key_path, const std::string& why,
                         const std::string& param_text)
    : std::runtime_error(message(param_text, file_path, key_path, why)),
      file(file_path),
      key(key_path),
      reason(why),
      param(param_text) {}

const std::vector<std::string>& configFiles() {
  static const std::vector<std::string> files = {"airframe",   "actuators", "plant",   "noise",
                                                 "ekf",        "controller", "failsafe", "scenario"};
  return files;
}

AirframeConfig loadAirframe(const fs::path& file) { return readAirframe(openFile(file, "airframe")); }

ScenarioConfig loadScenario(const fs::path& file) { return readScenario(openFile(file, "scenario")); }

std::vector<std::string> availableScenarios(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "scenarios", ec))
    if (e.is_regular_file(ec) && e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

ClosedLoopConfig loadConfig(const fs::path& dir, const std::string& scenario_name) {
  return loadFiles(dir, scenario_name, configFiles());
}

ClosedLoopConfig loadFiles(const fs::path& dir, const std::string& scenario_name, const std::vector<std::string>& files,
                           const std::vector<std::string>& params) {
  std::vector<std::string> loaded = {"airframe", "plant"};  // shared by every node
  for (const std::string& f : configFiles())
    if (std::find(files.begin(), files.end(), f) != files.end() && f != "airframe" && f != "plant") loaded.push_back(f);
  std::vector<Override> overrides;
  for (const std::string& p : params) overrides.push_back(parseOverride(p, loaded));
  const auto has = [&loaded](const char* f) { return std::find(loaded.begin(), loaded.end(), f) != loaded.end(); };
  const fs::path scenario = dir / "scenarios" / (scenario_name + ".yaml");
  const auto path = [&](const std::string& f) { return f == "scenario" ? scenario : dir / (f + ".yaml"); };
  const auto open = [&](const std::string& f) {
    std::vector<Override> mine;
    for (const Override& o : overrides)
      if (o.file == f) mine.push_back(o);
    return openFile(path(f), f, mine);
  };
  ClosedLoopConfig c;
  try {
    c.plant.airframe = readAirframe(open("airframe"));
    if (has("actuators")) c.plant.actuator = readActuators(open("actuators"));
    readPlant(open("plant"), c.plant);
    if (has("noise")) c.noise = readNoise(open("noise"));
    if (has("ekf")) c.ekf = readEkf(open("ekf"), c.plant.Ts_s);
    if (has("controller")) c.controller = readController(open("controller"), c.plant.Ts_s, c.feed);
    if (has("failsafe")) readFailsafe(open("failsafe"), c.validation, c.failsafe);
    // The plant must accept what the controller commands at its saturation.
    if (has("failsafe") && has("controller") && c.validation.surface_max_rad < c.controller.surface_limit_rad)
      throw ConfigError(path("failsafe").string(), "validation.surface_max_deg",
                        "must be at least controller.yaml surface_limit_deg (" +
                            num(rad2deg(c.controller.surface_limit_rad)) + "), got " +
                            num(rad2deg(c.validation.surface_max_rad)));
    if (has("scenario")) {
      const std::vector<std::string> names = availableScenarios(dir);
      if (std::find(names.begin(), names.end(), scenario_name) == names.end())
        throw ConfigError(scenario.string(), "",
                          "unknown scenario '" + scenario_name + "'; available: " + joined(names));
      c.scenario = readScenario(open("scenario"));
      // The run has llround(duration / period) samples: none at all is no run, and
      // more than an int64 holds has no defined count (llround's result is unspecified).
      const double samples = c.scenario.duration_s / c.plant.Ts_s;
      if (!(samples >= 0.5 && samples < 9.2e18))
        throw ConfigError(scenario.string(), "duration_s",
                          "must make between 1 and 9.2e18 samples of the " + num(c.plant.Ts_s) +
                              " s sample period (plant.yaml), got " + num(c.scenario.duration_s) + " s = " +
                              num(samples) + " samples");
    }
  } catch (const ConfigError& e) {
    if (e.param.empty())
      for (auto o = overrides.rbegin(); o != overrides.rend(); ++o)  // the last one given wins
        if (madeBy(*o, e.file, e.key, path(o->file))) throw ConfigError(e.file, e.key, e.reason, o->text);
    throw;
  }
  return c;
}

void checkOverrides(const fs::path& dir, const std::string& node, const std::vector<std::string>& params,
                    const std::string& scenario_name) {
  loadFiles(dir, scenario_name, nodeFiles(node), params);
}

}  // namespace fcs::config
