// The CCSDS AEM in KVN, every attitude type but the nutating spins
// (io/ccsds.hpp; the conventions are io/attitude_formats.hpp's).

#include "kvn.hpp"

#include "strapdown/io/attitude_formats.hpp"
#include "strapdown/io/ccsds.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace strapdown::io {

namespace detail {
namespace {

/// An AEM attitude type: how many numbers follow a data line's epoch, and
/// what they are.
enum class AemForm { quaternion, quaternion_derivative, quaternion_rate, quaternion_angvel, euler, euler_derivative,
                     euler_angvel, spin };
struct AemType {
  const char* name;
  AemForm form;
  std::size_t numbers;
};
const std::vector<AemType>& aem_types() {
  static const std::vector<AemType> t = {
      {"QUATERNION", AemForm::quaternion, 4},
      {"QUATERNION/DERIVATIVE", AemForm::quaternion_derivative, 8},
      {"QUATERNION/RATE", AemForm::quaternion_rate, 7},
      {"QUATERNION/ANGVEL", AemForm::quaternion_angvel, 7},
      {"EULER_ANGLE", AemForm::euler, 3},
      {"EULER_ANGLE/RATE", AemForm::euler_derivative, 6},  // 1.0's name of 2.0's EULER_ANGLE/DERIVATIVE
      {"EULER_ANGLE/DERIVATIVE", AemForm::euler_derivative, 6},
      {"EULER_ANGLE/ANGVEL", AemForm::euler_angvel, 6},
      {"SPIN", AemForm::spin, 4}};
  return t;
}
bool is_quaternion(AemForm f) { return f <= AemForm::quaternion_angvel; }
bool is_euler(AemForm f) { return f >= AemForm::euler && f <= AemForm::euler_angvel; }
bool has_angvel(AemForm f) { return f == AemForm::quaternion_angvel || f == AemForm::euler_angvel; }

/// How one segment's data lines read, from its metadata.
struct AemSegment {
  const AemType* type = nullptr;
  bool to_body = true;        ///< the direction runs from the inertial frame to the body
  bool scalar_first = false;  ///< the quaternion's QC first
  EulerSequence seq{};
  bool rate_in_to = true;     ///< an angular velocity in the direction's "to" axes
  Epoch start, stop;
};

using Metadata = std::map<std::string, KvnValue>;

/// The segment's ATTITUDE_TYPE, spelt with a space or an underscore, in any
/// case; refused by name when not read.
const AemType& segment_type(const KvnReader& rd, const Metadata& meta) {
  const KvnValue& type_value = meta.at("ATTITUDE_TYPE");
  std::string type_name = upper(type_value.value);
  std::replace(type_name.begin(), type_name.end(), ' ', '_');
  const auto type = std::find_if(aem_types().begin(), aem_types().end(),
                                 [&](const AemType& t) { return type_name == t.name; });
  if (type == aem_types().end()) {
    std::vector<std::string> type_names;
    for (const AemType& t : aem_types()) type_names.push_back(t.name);
    const bool nutation = type_name == "SPIN/NUTATION" || type_name == "SPIN/NUTATION_MOM";
    rd.fail(type_value.line, type_value.column,
            "unsupported ATTITUDE_TYPE '" + type_value.value + "'" + (nutation ? " (a nutating spin is not read)" : "") +
                " (supported: " + KvnReader::join(type_names) + ")");
  }
  return *type;
}

/// The frames: one of REF_FRAME_A and REF_FRAME_B inertial (named as
/// inertial_frame() names it, the same in every segment), the other the
/// body; and the direction, A2B (2.0's only one) or B2A. Sets seg.to_body;
/// returns whether A is the inertial frame, and whether the direction is A2B.
std::pair<bool, bool> segment_frames(const KvnReader& rd, Metadata& meta, std::optional<KvnValue>& frame,
                                     std::optional<KvnValue>& time_system, AemSegment& seg) {
  const KvnValue& a = meta.at("REF_FRAME_A");
  const KvnValue& b = meta.at("REF_FRAME_B");
  const auto fa = inertial_frame(a.value), fb = inertial_frame(b.value);
  if (bool(fa) == bool(fb)) {
    const KvnValue& bad = fa ? b : a;
    const std::string key = fa ? "REF_FRAME_B" : "REF_FRAME_A";
    rd.fail(bad.line, bad.column,
            fa ? "REF_FRAME_A ('" + a.value + "') and REF_FRAME_B ('" + b.value + "') are both inertial frames; one must be the body"
               : "neither REF_FRAME_A ('" + a.value + "') nor REF_FRAME_B ('" + b.value +
                     "') is an inertial frame: one must be the inertial frame and the other the body; " +
                     frame_refusal(key, bad.value));
  }
  KvnValue inertial = fa ? a : b;
  inertial.value = fa ? *fa : *fb;
  meta[fa ? "REF_FRAME_A" : "REF_FRAME_B"] = inertial;
  expect_same(rd, meta, fa ? "REF_FRAME_A" : "REF_FRAME_B", frame);
  expect_same(rd, meta, "TIME_SYSTEM", time_system);
  bool a2b = true;
  if (meta.count("ATTITUDE_DIR")) {
    expect_value(rd, meta, "ATTITUDE_DIR", {"A2B", "B2A"});
    a2b = meta.at("ATTITUDE_DIR").value == "A2B";
  }
  seg.to_body = a2b == bool(fa);
  return {bool(fa), a2b};
}

/// What the type needs besides the frames: the quaternion's order (1.0
/// says; 2.0 writes QC last), the Euler sequence, and the frame of an
/// angular velocity (the direction's "to" frame or its "from" frame).
void segment_conventions(const KvnReader& rd, const Metadata& meta, bool v1, bool a_inertial, bool a2b,
                         AemSegment& seg) {
  const AemType& type = *seg.type;
  const KvnValue& type_value = meta.at("ATTITUDE_TYPE");
  const auto need = [&](const std::string& key, const std::string& why) -> const KvnValue& {
    if (!meta.count(key))
      rd.fail(type_value.line, type_value.column,
              "ATTITUDE_TYPE " + std::string(type.name) + " needs '" + key + "' in the metadata (" + why + ")");
    return meta.at(key);
  };
  if (is_quaternion(type.form)) {
    if (v1) need("QUATERNION_TYPE", "FIRST or LAST: where the scalar QC stands");
    if (meta.count("QUATERNION_TYPE")) {
      expect_value(rd, meta, "QUATERNION_TYPE", {"FIRST", "LAST"});
      seg.scalar_first = meta.at("QUATERNION_TYPE").value == "FIRST";
    }
  }
  if (is_euler(type.form)) {
    const KvnValue& s = need("EULER_ROT_SEQ", "the axes of the three turns, such as 321 or ZYX");
    const auto parsed = parse_euler_sequence(s.value);
    if (!parsed)
      rd.fail(s.line, s.column, "EULER_ROT_SEQ '" + s.value + "' is not a rotation sequence (three axes 1, 2, 3 or X, Y, Z, "
                                "no two consecutive the same: 121, 123, 131, 132, 212, 213, 231, 232, 312, 313, 321, 323)");
    seg.seq = *parsed;
  } else if (type.form == AemForm::spin) {
    seg.seq = spin_sequence;
  }
  if (has_angvel(type.form)) {
    const std::string key = meta.count("ANGVEL_FRAME") || !meta.count("RATE_FRAME") ? "ANGVEL_FRAME" : "RATE_FRAME";
    const KvnValue& f = need(key, "the frame of the angular velocity: REF_FRAME_A or REF_FRAME_B");
    const KvnValue& a = meta.at("REF_FRAME_A");
    const KvnValue& b = meta.at("REF_FRAME_B");
    const std::optional<std::string> fa = a_inertial ? inertial_frame(a.value) : std::nullopt;
    const std::optional<std::string> fb = a_inertial ? std::nullopt : inertial_frame(b.value);
    const std::string u = upper(f.value);
    const bool is_a = u == "REF_FRAME_A" || u == upper(a.value) || (fa && inertial_frame(u) == fa);
    const bool is_b = u == "REF_FRAME_B" || u == upper(b.value) || (fb && inertial_frame(u) == fb);
    if (is_a == is_b)
      rd.fail(f.line, f.column, key + " '" + f.value + "' must name REF_FRAME_A ('" + a.value + "') or REF_FRAME_B ('" + b.value + "')");
    seg.rate_in_to = is_b == a2b;
  }
}

/// One segment's metadata, META_START to META_STOP, checked against the
/// other segments' (`frame`, `time_system`).
AemSegment read_segment(KvnReader& rd, bool v1, std::optional<KvnValue>& frame, std::optional<KvnValue>& time_system) {
  static const std::vector<std::string> keys = {
      "OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME_A", "REF_FRAME_B", "ATTITUDE_DIR", "TIME_SYSTEM",
      "START_TIME", "USEABLE_START_TIME", "USEABLE_STOP_TIME", "STOP_TIME", "ATTITUDE_TYPE", "QUATERNION_TYPE",
      "EULER_ROT_SEQ", "RATE_FRAME", "ANGVEL_FRAME", "INTERPOLATION_METHOD", "INTERPOLATION_DEGREE"};
  rd.expect("META_START", "to begin a segment");
  std::vector<std::string> required = {"OBJECT_NAME", "OBJECT_ID", "REF_FRAME_A", "REF_FRAME_B", "TIME_SYSTEM",
                                       "START_TIME", "STOP_TIME", "ATTITUDE_TYPE"};
  if (v1) required.push_back("ATTITUDE_DIR");  // 2.0 always runs from A to B
  Metadata meta = rd.block("metadata", "META_STOP", keys, required);
  AemSegment seg;
  seg.type = &segment_type(rd, meta);
  const auto [a_inertial, a2b] = segment_frames(rd, meta, frame, time_system, seg);
  segment_conventions(rd, meta, v1, a_inertial, a2b, seg);
  seg.start = rd.epoch(meta, "START_TIME");
  seg.stop = rd.epoch(meta, "STOP_TIME");
  return seg;
}

/// The body attitude (to inertial) and rate of one data line's numbers
/// `c`; a quaternion's norm refused at `column` of line l.
BodyAttitude body_of(const AemSegment& seg, const double (&c)[8], const KvnReader& rd, const KvnLine& l, int column) {
  const AemForm form = seg.type->form;
  const double deg = units::rad_per_deg;
  DirectedAttitude att;
  Eigen::Quaterniond q_ib_raw, dq_raw;
  bool from_dq = false;
  if (is_quaternion(form)) {
    const Eigen::Quaterniond q = seg.scalar_first ? Eigen::Quaterniond(c[0], c[1], c[2], c[3]) : Eigen::Quaterniond(c[3], c[0], c[1], c[2]);
    if (const auto problem = quaternion_norm_problem(q)) rd.fail(l.line, column, *problem);
    att.T = q.normalized().toRotationMatrix().transpose();  // X_to = R(q)^T X_from
    if (form == AemForm::quaternion_derivative) {
      const Eigen::Quaterniond dq = seg.scalar_first ? Eigen::Quaterniond(c[4], c[5], c[6], c[7]) : Eigen::Quaterniond(c[7], c[4], c[5], c[6]);
      // Body to inertial is q (to the body) or its conjugate.
      q_ib_raw = seg.to_body ? q : q.conjugate();
      dq_raw = seg.to_body ? dq : dq.conjugate();
      from_dq = true;
    }
  } else {
    const Vector3d angles = form == AemForm::spin ? spin_angles(c[0] * deg, c[1] * deg, c[2] * deg)
                                                  : Vector3d(c[0] * deg, c[1] * deg, c[2] * deg);
    att.T = euler_transform(seg.seq, angles);
    if (form == AemForm::euler_derivative) att.w_to = euler_rate(seg.seq, angles, Vector3d(c[3] * deg, c[4] * deg, c[5] * deg));
    if (form == AemForm::spin) att.w_to = Vector3d(0, 0, c[3] * deg);  // about the body's z: the spin axis holds still
  }
  if (has_angvel(form)) {  // the last three numbers, in the direction's "to" or "from" axes
    const std::size_t r = seg.type->numbers - 3;
    const Vector3d w(c[r] * deg, c[r + 1] * deg, c[r + 2] * deg);
    att.w_to = seg.rate_in_to ? w : Vector3d(att.T * w);
  }
  BodyAttitude body = body_attitude(att, seg.to_body);
  if (from_dq) body.w_b = quaternion_rate(q_ib_raw, dq_raw);
  if (form == AemForm::spin && !seg.to_body) body.w_b.reset();  // a spin of the inertial frame: derived instead
  return body;
}

/// The segment's data lines, DATA_START to DATA_STOP, into `out`.
void read_data(KvnReader& rd, const AemSegment& seg, AttitudeEphemeris& out) {
  rd.expect("DATA_START", "after META_STOP");
  const AemType& type = *seg.type;
  for (;;) {
    if (rd.done()) rd.fail_end("the data that follow DATA_START have no DATA_STOP");
    const KvnLine& l = rd.next();
    if (l.text == "DATA_STOP") break;
    const auto cells = data_cells(l);
    if (cells.size() != type.numbers + 1)
      rd.fail(l.line, l.column, "an AEM " + std::string(type.name) + " data line is an epoch and " +
                                    std::to_string(type.numbers) + " numbers, not " + std::to_string(cells.size() - 1) +
                                    " ('" + l.text + "')");
    out.epochs.push_back(data_epoch(rd, cells[0], l.line, seg.start, seg.stop));
    double c[8];
    for (std::size_t k = 0; k < type.numbers; ++k)
      c[k] = rd.number(cells[k + 1], l.line, "attitude value " + std::to_string(k + 1));
    const BodyAttitude body = body_of(seg, c, rd, l, cells[1].second);
    out.q_ib.push_back(body.q_ib);
    out.w_b.push_back(body.w_b);
    out.lines.push_back(l.line);
    out.columns.push_back(cells[1].second);
  }
}

}  // namespace
}  // namespace detail

AttitudeEphemeris parse_aem(const std::string& text, const std::string& name) {
  detail::KvnReader rd(text, name);
  const bool v1 = detail::read_header(rd, "CCSDS_AEM_VERS", {"1.0", "2.0"}) == "1.0";
  AttitudeEphemeris out;
  std::optional<detail::KvnValue> frame, time_system;
  while (!rd.done()) {
    const detail::AemSegment seg = detail::read_segment(rd, v1, frame, time_system);
    detail::read_data(rd, seg, out);
  }
  if (!frame) rd.fail_end("the file has no segment (META_START ... META_STOP, DATA_START ... DATA_STOP)");
  out.frame = frame->value;
  out.frame_line = frame->line;
  out.time_system = time_system->value;
  return out;
}

}  // namespace strapdown::io
