// C3D reader. See include/rea/io/c3d.hpp for what is supported and why it is our own code.
//
// File layout (C3D user guide): 512-byte blocks. Block 1 is the header (16-bit words in the
// processor's byte order): byte 0 = first parameter block, byte 1 = 0x50; word 2 = points,
// word 3 = analog samples per frame (all channels), words 4/5 = first/last frame, words 7-8 =
// scale (float), word 9 = first data block, word 10 = analog samples per channel per frame,
// words 11-12 = frame rate (float). The parameter section starts with 4 bytes whose last is
// the processor type (83 + 1/2/3), then group and parameter records chained by 16-bit offsets.
// The data section holds, per frame, 4 values (x, y, z, residual word) per point followed by
// the analog samples (sample-major, channel-minor); values are int16 or float by the sign of
// the scale.
#include "rea/io/c3d.hpp"

#include "text_util.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>

namespace rea::io {

using namespace detail;

double decodeVaxFloat(const unsigned char b[4]) {
  // VAX F-floating: two little-endian 16-bit words; the first holds sign (bit 15), an
  // excess-128 exponent (bits 14-7) and the top 7 fraction bits, the second the low 16 fraction
  // bits. The value is 0.1fff...(binary) x 2^(exp-128) with a hidden leading 1 after the point,
  // i.e. (2^23 + fraction) x 2^(exp - 152). Reading the word-swapped bits as an IEEE single
  // gives 4x this value, hence the usual "swap words and divide by 4"; computing it directly
  // also covers exponent 255 (finite in VAX, infinity in IEEE) and exponent 0 (zero in VAX).
  const std::uint32_t w1 = static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8);
  const std::uint32_t w2 = static_cast<std::uint32_t>(b[2]) | (static_cast<std::uint32_t>(b[3]) << 8);
  const bool negative = (w1 & 0x8000u) != 0;
  const int exponent = static_cast<int>((w1 >> 7) & 0xFFu);
  const std::uint32_t fraction = ((w1 & 0x7Fu) << 16) | w2;
  if (exponent == 0) return 0.0;  // true zero (sign 0) or reserved operand (sign 1): read as 0
  const double v = std::ldexp(static_cast<double>(0x800000u | fraction), exponent - 152);
  return negative ? -v : v;
}

namespace {

/// A parameter or data number as an int. Out of int range or NaN (a corrupt file) gives -1,
/// which every caller reports as invalid, instead of an undefined conversion.
int asInt(double v) { return v >= -2147483648.0 && v <= 2147483647.0 ? static_cast<int>(v) : -1; }

constexpr int kIntel = 84, kDec = 85, kMips = 86;

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string rtrim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0' || s.back() == '\t')) s.pop_back();
  return s;
}

class Bytes {
 public:
  Bytes(const std::string& path, std::vector<unsigned char> data) : path_(path), d_(std::move(data)) {}
  std::size_t size() const { return d_.size(); }
  void setProcessor(int p) { proc_ = p; }
  int processor() const { return proc_; }

  [[noreturn]] void fail(std::size_t offset, const std::string& what) const {
    throw InputError(path_ + ": byte offset " + std::to_string(offset) + ": " + what);
  }
  void need(std::size_t offset, std::size_t n, const std::string& what) const {
    if (offset > d_.size() || n > d_.size() - offset)
      fail(offset, "truncated file: " + what + " needs " + std::to_string(n) + " byte(s) here but the file has only " +
                       std::to_string(d_.size()) + " bytes");
  }
  std::uint8_t u8(std::size_t o, const std::string& what) const {
    need(o, 1, what);
    return d_[o];
  }
  std::int8_t i8(std::size_t o, const std::string& what) const { return static_cast<std::int8_t>(u8(o, what)); }
  std::uint16_t u16(std::size_t o, const std::string& what) const {
    need(o, 2, what);
    return u16raw(o);
  }
  std::int16_t i16(std::size_t o, const std::string& what) const { return static_cast<std::int16_t>(u16(o, what)); }
  double f32(std::size_t o, const std::string& what) const {
    need(o, 4, what);
    return f32raw(o);
  }
  std::string chars(std::size_t o, std::size_t n, const std::string& what) const {
    need(o, n, what);
    return std::string(reinterpret_cast<const char*>(d_.data() + o), n);
  }
  // Unchecked versions for the data block (its size is checked once up front).
  std::uint16_t u16raw(std::size_t o) const {
    if (proc_ == kMips) return static_cast<std::uint16_t>((d_[o] << 8) | d_[o + 1]);
    return static_cast<std::uint16_t>(d_[o] | (d_[o + 1] << 8));
  }
  double f32raw(std::size_t o) const {
    if (proc_ == kDec) return decodeVaxFloat(&d_[o]);
    std::uint32_t bits;
    if (proc_ == kMips)
      bits = (std::uint32_t(d_[o]) << 24) | (std::uint32_t(d_[o + 1]) << 16) | (std::uint32_t(d_[o + 2]) << 8) |
             std::uint32_t(d_[o + 3]);
    else
      bits = std::uint32_t(d_[o]) | (std::uint32_t(d_[o + 1]) << 8) | (std::uint32_t(d_[o + 2]) << 16) |
             (std::uint32_t(d_[o + 3]) << 24);
    float f;
    std::memcpy(&f, &bits, 4);
    return static_cast<double>(f);
  }

 private:
  const std::string& path_;
  std::vector<unsigned char> d_;
  int proc_ = kIntel;
};

double lengthUnitToMetres(const std::string& units) {
  const std::string u = toLower(trim(units));
  if (u == "mm") return 1e-3;
  if (u == "cm") return 1e-2;
  if (u == "m") return 1.0;
  return 0.0;
}

struct ParamView {
  const C3dFile& file;
  const std::string& path;

  const C3dParameter* get(const char* g, const char* n) const { return file.parameter(g, n); }
  std::string where(const char* g, const char* n) const {
    const C3dParameter* p = get(g, n);
    return path + ": parameter " + g + ":" + n +
           (p ? " (byte offset " + std::to_string(p->byteOffset) + ")" : std::string()) + ": ";
  }
  std::vector<double> numbers(const char* g, const char* n) const {
    const C3dParameter* p = get(g, n);
    if (!p) return {};
    if (p->type == -1) throw InputError(where(g, n) + "expected numbers, found characters");
    return p->numbers;
  }
  std::vector<std::string> strings(const char* g, const char* n) const {
    const C3dParameter* p = get(g, n);
    if (!p) return {};
    if (p->type != -1) throw InputError(where(g, n) + "expected characters, found numbers");
    return p->strings;
  }
  // LABELS, LABELS2, LABELS3, ... concatenated.
  std::vector<std::string> continued(const char* g, const char* base) const {
    std::vector<std::string> out = strings(g, base);
    for (int k = 2;; ++k) {
      const std::string n = std::string(base) + std::to_string(k);
      if (!get(g, n.c_str())) break;
      const auto more = strings(g, n.c_str());
      out.insert(out.end(), more.begin(), more.end());
    }
    return out;
  }
};

void parseParameters(const Bytes& b, std::size_t start, C3dFile& file, Warnings* warnings, const std::string& path) {
  std::map<int, C3dGroup> groups;
  std::vector<std::pair<int, C3dParameter>> params;
  std::size_t p = start + 4;
  while (p + 2 <= b.size()) {
    const int nameLen = b.i8(p, "parameter record name length");
    const int id = b.i8(p + 1, "parameter record group id");
    if (nameLen == 0 || id == 0) break;
    const std::size_t n = static_cast<std::size_t>(std::abs(nameLen));
    const std::string name = upper(b.chars(p + 2, n, "parameter record name"));
    const std::size_t offField = p + 2 + n;
    const int next = b.i16(offField, "offset to next record after " + name);
    std::size_t q = offField + 2;
    if (id < 0) {
      C3dGroup g;
      g.name = name;
      g.id = -id;
      const std::size_t dl = b.u8(q, "description length of group " + name);
      g.description = b.chars(q + 1, dl, "description of group " + name);
      if (groups.count(-id)) {
        if (warnings)
          warnings->push_back(path + ": byte offset " + std::to_string(p) + ": group id " + std::to_string(-id) +
                              " defined twice (" + groups[-id].name + ", " + name + "); keeping the first");
      } else {
        groups[-id] = g;
      }
    } else {
      C3dParameter prm;
      prm.name = name;
      prm.locked = nameLen < 0;
      prm.byteOffset = static_cast<long>(p);
      const std::string what = "parameter " + name;
      prm.type = b.i8(q, what + " type");
      if (prm.type != -1 && prm.type != 1 && prm.type != 2 && prm.type != 4)
        b.fail(q, what + ": unknown data type " + std::to_string(prm.type) +
                      " (expected -1 char, 1 byte, 2 integer or 4 float)");
      const int nd = b.u8(q + 1, what + " dimension count");
      std::size_t count = 1;
      for (int k = 0; k < nd; ++k) {
        prm.dims.push_back(b.u8(q + 2 + k, what + " dimensions"));
        count *= static_cast<std::size_t>(prm.dims.back());
      }
      const std::size_t elem = static_cast<std::size_t>(std::abs(prm.type));
      const std::size_t dataAt = q + 2 + nd;
      b.need(dataAt, count * elem, what + " data");
      if (prm.type == -1) {
        const std::string all = b.chars(dataAt, count, what + " data");
        if (nd <= 1) {
          prm.strings.push_back(rtrim(all));
        } else {
          const std::size_t len = static_cast<std::size_t>(prm.dims[0]);
          for (std::size_t s = 0; len > 0 && s < count / len; ++s)
            prm.strings.push_back(rtrim(all.substr(s * len, len)));
        }
      } else {
        prm.numbers.reserve(count);
        for (std::size_t k = 0; k < count; ++k) {
          const std::size_t o = dataAt + k * elem;
          if (prm.type == 1)
            prm.numbers.push_back(b.i8(o, what));
          else if (prm.type == 2)
            prm.numbers.push_back(b.i16(o, what));
          else
            prm.numbers.push_back(b.f32(o, what));
        }
      }
      const std::size_t descAt = dataAt + count * elem;
      const std::size_t dl = b.u8(descAt, what + " description length");
      prm.description = b.chars(descAt + 1, dl, what + " description");
      params.emplace_back(id, std::move(prm));
    }
    if (next == 0) break;
    if (next < 0)
      b.fail(offField, "negative offset " + std::to_string(next) +
                           " to the record "
                           "after " +
                           name + " (expected a positive offset or 0)");
    p = offField + static_cast<std::size_t>(next);
  }
  for (auto& [id, prm] : params) {
    auto it = groups.find(id);
    if (it == groups.end()) {
      if (warnings)
        warnings->push_back(path + ": parameter " + prm.name + " (byte offset " + std::to_string(prm.byteOffset) +
                            ") belongs to undefined group id " + std::to_string(id) + "; kept in group UNDEFINED_" +
                            std::to_string(id));
      C3dGroup g;
      g.id = id;
      g.name = "UNDEFINED_" + std::to_string(id);
      it = groups.emplace(id, g).first;
    }
    prm.group = it->second.name;
    it->second.parameters.push_back(std::move(prm));
  }
  for (auto& [id, g] : groups) file.groups.push_back(std::move(g));
}

// Unit scale of a moment channel to N m.
double momentScale(const std::string& unitsIn, double lengthScale, const std::string& where, Warnings* warnings) {
  std::string u;
  for (char c : toLower(unitsIn))
    if (c != ' ' && c != '.' && c != '*' && c != '-' && c != '\0') u.push_back(c);
  if (u == "nmm") return 1e-3;
  if (u == "nm") return 1.0;
  if (u.empty()) {
    if (warnings) warnings->push_back(where + "moment channel has no ANALOG:UNITS; assuming N x POINT:UNITS");
    return lengthScale;
  }
  throw InputError(where + "moment channel units " + quote(unitsIn) +
                   " not understood "
                   "(expected Nmm or Nm)");
}

double lengthScaleOf(const std::string& unitsIn, double fallback, const std::string& where, Warnings* warnings) {
  if (trim(unitsIn).empty()) {
    if (warnings) warnings->push_back(where + "COP channel has no ANALOG:UNITS; assuming POINT:UNITS");
    return fallback;
  }
  const double s = lengthUnitToMetres(unitsIn);
  if (s == 0)
    throw InputError(where + "COP channel units " + quote(unitsIn) + " not understood (expected mm, cm or m)");
  return s;
}

// The spec's ORIGIN (types 2, 4) points from the transducer to the surface centre, so z < 0.
// Some systems (Qualisys) store the vector the other way round; ezc3d and Visual3D then negate
// all three components, and so do we, saying so.
void flipOrigin(ForcePlateData& fp, const ParamView& pv, int pl, Warnings* warnings) {
  const Eigen::Vector3d stored = fp.origin;
  fp.origin = -stored;
  fp.originFlipped = true;
  if (!warnings) return;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "platform %d stores (%.4g, %.4g, %.4g) m with z > 0; using (%.4g, %.4g, %.4g) m "
                "(the spec's z < 0: the surface lies above the transducer), as ezc3d and Visual3D do",
                pl + 1, stored.x(), stored.y(), stored.z(), fp.origin.x(), fp.origin.y(), fp.origin.z());
  warnings->push_back(pv.where("FORCE_PLATFORM", "ORIGIN") + buf);
}

// EVENT:CONTEXTS/LABELS/TIMES (TIMES: 2 x USED, minutes then seconds from the first sample of
// the capture, the time base of `points.times`).
void readEvents(C3dFile& file, const ParamView& pv) {
  const auto times = pv.numbers("EVENT", "TIMES");
  const auto labels = pv.strings("EVENT", "LABELS");
  const auto contexts = pv.strings("EVENT", "CONTEXTS");
  const auto usedV = pv.numbers("EVENT", "USED");
  const std::size_t used = usedV.empty() ? labels.size() : static_cast<std::size_t>(std::max(0, asInt(usedV[0])));
  if (used == 0) return;
  if (times.size() < 2 * used || labels.size() < used)
    throw InputError(pv.where("EVENT", "TIMES") + "EVENT:USED = " + std::to_string(used) + " needs " +
                     std::to_string(2 * used) + " TIMES values and " + std::to_string(used) + " LABELS; found " +
                     std::to_string(times.size()) + " and " + std::to_string(labels.size()));
  const auto subjects = pv.strings("EVENT", "SUBJECTS");
  for (std::size_t e = 0; e < used; ++e) {
    C3dEvent ev;
    ev.label = labels[e];
    ev.context = e < contexts.size() ? contexts[e] : std::string();
    ev.subject = e < subjects.size() ? subjects[e] : std::string();
    ev.time = 60.0 * times[2 * e] + times[2 * e + 1];
    file.events.push_back(ev);
  }
}

void computeForcePlates(C3dFile& file, const ParamView& pv, double lengthScale, const C3dReadOptions& opt,
                        Warnings* warnings) {
  const C3dParameter* usedP = pv.get("FORCE_PLATFORM", "USED");
  if (!usedP) return;
  const auto usedV = pv.numbers("FORCE_PLATFORM", "USED");
  const int used = usedV.empty() ? 0 : asInt(usedV[0]);
  if (used <= 0) return;
  const auto types = pv.numbers("FORCE_PLATFORM", "TYPE");
  const auto channel = pv.numbers("FORCE_PLATFORM", "CHANNEL");
  const auto corners = pv.numbers("FORCE_PLATFORM", "CORNERS");
  const auto origin = pv.numbers("FORCE_PLATFORM", "ORIGIN");
  const auto cal = pv.numbers("FORCE_PLATFORM", "CAL_MATRIX");
  const C3dParameter* chP = pv.get("FORCE_PLATFORM", "CHANNEL");
  if (static_cast<int>(types.size()) < used)
    throw InputError(pv.where("FORCE_PLATFORM", "TYPE") + "expected " + std::to_string(used) +
                     " values (FORCE_PLATFORM:USED), found " + std::to_string(types.size()));
  if (!chP || chP->dims.empty())
    throw InputError(pv.where("FORCE_PLATFORM", "CHANNEL") +
                     "missing: needed to find the "
                     "analog channels of the " +
                     std::to_string(used) + " force platform(s)");
  const std::size_t perPlate = static_cast<std::size_t>(chP->dims[0]);
  if (channel.size() < perPlate * used)
    throw InputError(pv.where("FORCE_PLATFORM", "CHANNEL") + "expected " + std::to_string(used) + " columns of " +
                     std::to_string(perPlate) + ", found " + std::to_string(channel.size()) + " values");
  if (corners.size() < 12u * used)
    throw InputError(pv.where("FORCE_PLATFORM", "CORNERS") + "expected 3 x 4 x " + std::to_string(used) +
                     " values, found " + std::to_string(corners.size()));
  const Eigen::Index nS = file.analogs.cols();
  for (int pl = 0; pl < used; ++pl) {
    ForcePlateData fp;
    fp.type = asInt(types[pl]);
    const std::string where =
        pv.path + ": force platform " + std::to_string(pl + 1) + " (type " + std::to_string(fp.type) + "): ";
    if (fp.type < 1 || fp.type > 4)
      throw InputError(pv.where("FORCE_PLATFORM", "TYPE") + "platform " + std::to_string(pl + 1) + " has type " +
                       std::to_string(fp.type) + "; supported types are 1 to 4");
    const std::size_t nch = fp.type == 3 ? 8 : 6;
    if (perPlate < nch)
      throw InputError(pv.where("FORCE_PLATFORM", "CHANNEL") + "type " + std::to_string(fp.type) + " needs " +
                       std::to_string(nch) +
                       " channels per platform, the parameter "
                       "has " +
                       std::to_string(perPlate));
    for (std::size_t k = 0; k < nch; ++k) {
      const int c = asInt(channel[pl * perPlate + k]);
      if (c < 1 || c > file.analogs.rows())
        throw InputError(pv.where("FORCE_PLATFORM", "CHANNEL") + "platform " + std::to_string(pl + 1) + " channel " +
                         std::to_string(k + 1) + " = " + std::to_string(c) + " is not an analog channel (1.." +
                         std::to_string(file.analogs.rows()) + ")");
      fp.channels.push_back(c - 1);
    }
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 3; ++i) fp.corners(i, k) = corners[12 * pl + 3 * k + i] * lengthScale;
    if (origin.size() >= 3u * (pl + 1))
      fp.origin << origin[3 * pl] * lengthScale, origin[3 * pl + 1] * lengthScale, origin[3 * pl + 2] * lengthScale;
    else if (fp.type != 1)
      throw InputError(pv.where("FORCE_PLATFORM", "ORIGIN") + "expected 3 values for platform " +
                       std::to_string(pl + 1) + ", found " + std::to_string(origin.size()) + " in all");
    if ((fp.type == 2 || fp.type == 4) && fp.origin.z() > 0) flipOrigin(fp, pv, pl, warnings);
    // Plate axes from the corners.
    const Eigen::Vector3d x = fp.corners.col(0) - fp.corners.col(1);
    const Eigen::Vector3d yt = fp.corners.col(0) - fp.corners.col(3);
    const Eigen::Vector3d zt = x.cross(yt);
    if (x.norm() < 1e-9 || zt.norm() < 1e-12)
      throw InputError(pv.where("FORCE_PLATFORM", "CORNERS") + "platform " + std::to_string(pl + 1) +
                       " corners are degenerate (no plane)");
    fp.rotation.col(0) = x.normalized();
    fp.rotation.col(2) = zt.normalized();
    fp.rotation.col(1) = fp.rotation.col(2).cross(fp.rotation.col(0));
    const Eigen::Vector3d centre = fp.corners.rowwise().mean();
    // Offset of the working-surface centre from the transducer origin, plate axes.
    Eigen::Vector3d surfaceOffset = fp.origin;
    if (fp.type == 3) surfaceOffset << 0, 0, fp.origin.z();
    if (fp.type == 1) surfaceOffset.setZero();
    fp.transducerOrigin = centre - fp.rotation * surfaceOffset;
    if (fp.type == 4) {
      if (cal.size() < 36u * (pl + 1))
        throw InputError(pv.where("FORCE_PLATFORM", "CAL_MATRIX") + "type 4 platform " + std::to_string(pl + 1) +
                         " needs a 6 x 6 matrix; found " + std::to_string(cal.size()) + " values in all");
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) fp.calMatrix(r, c) = cal[36 * pl + r + 6 * c];
    }
    auto unitsOf = [&](std::size_t k) {
      const int c = fp.channels[k];
      return c < static_cast<int>(file.analogUnits.size()) ? file.analogUnits[c] : std::string();
    };
    double mScale[3] = {1, 1, 1};
    double pScale = 1;
    if (fp.type == 2) {
      for (int k = 0; k < 3; ++k) mScale[k] = momentScale(unitsOf(3 + k), lengthScale, where, warnings);
    } else if (fp.type == 4) {
      for (double& s : mScale) s = lengthScale;  // N x POINT:UNITS after CAL_MATRIX
    } else if (fp.type == 1) {
      pScale = lengthScaleOf(unitsOf(3), lengthScale, where, warnings);
      mScale[2] = momentScale(unitsOf(5), lengthScale, where, warnings);
    }
    fp.force.resize(3, nS);
    fp.cop.resize(3, nS);
    fp.freeMoment.resize(3, nS);
    fp.localForce.resize(3, nS);
    fp.localMoment.resize(3, nS);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (Eigen::Index s = 0; s < nS; ++s) {
      auto ch = [&](std::size_t k) { return file.analogs(fp.channels[k], s); };
      Eigen::Vector3d F, M;
      Eigen::Vector3d copLocal;  // relative to the transducer origin
      double Tz = 0;
      bool defined = false;
      if (fp.type == 1) {
        F << ch(0), ch(1), ch(2);
        copLocal << ch(3) * pScale, ch(4) * pScale, 0.0;
        Tz = ch(5) * mScale[2];
        defined = std::abs(F.z()) >= opt.copThreshold;
        M = copLocal.cross(F) + Eigen::Vector3d(0, 0, Tz);
      } else {
        if (fp.type == 3) {
          const double a = fp.origin.x(), b = fp.origin.y();
          const double fx12 = ch(0), fx34 = ch(1), fy14 = ch(2), fy23 = ch(3);
          const double fz1 = ch(4), fz2 = ch(5), fz3 = ch(6), fz4 = ch(7);
          F << fx12 + fx34, fy14 + fy23, fz1 + fz2 + fz3 + fz4;
          M << b * (fz1 + fz2 - fz3 - fz4), a * (-fz1 + fz2 + fz3 - fz4), b * (-fx12 + fx34) + a * (fy14 - fy23);
        } else {
          Eigen::Matrix<double, 6, 1> w;
          for (int k = 0; k < 6; ++k) w[k] = ch(k);
          if (fp.type == 4) w = fp.calMatrix * w;
          F = w.head<3>();
          M << w[3] * mScale[0], w[4] * mScale[1], w[5] * mScale[2];
        }
        const double c = surfaceOffset.z();
        defined = std::abs(F.z()) >= opt.copThreshold;
        if (defined) {
          const double px = (c * F.x() - M.y()) / F.z();
          const double py = (M.x() + c * F.y()) / F.z();
          copLocal << px, py, c;
          Tz = M.z() - px * F.y() + py * F.x();
        }
      }
      fp.localForce.col(s) = F;
      fp.localMoment.col(s) = M;
      fp.force.col(s) = fp.rotation * F;
      if (defined) {
        const Eigen::Vector3d copLab = fp.type == 1 ? Eigen::Vector3d(centre + fp.rotation * copLocal)
                                                    : Eigen::Vector3d(fp.transducerOrigin + fp.rotation * copLocal);
        fp.cop.col(s) = copLab;
        fp.freeMoment.col(s) = fp.rotation.col(2) * Tz;
      } else {
        fp.cop.col(s).setConstant(nan);
        fp.freeMoment.col(s).setZero();
      }
    }
    file.forcePlates.push_back(std::move(fp));
  }
}

}  // namespace

const C3dGroup* C3dFile::group(const std::string& name) const {
  const std::string u = upper(name);
  for (const auto& g : groups)
    if (g.name == u) return &g;
  return nullptr;
}

const C3dParameter* C3dFile::parameter(const std::string& g, const std::string& name) const {
  const C3dGroup* grp = group(g);
  if (!grp) return nullptr;
  const std::string u = upper(name);
  for (const auto& p : grp->parameters)
    if (p.name == u) return &p;
  return nullptr;
}

int C3dFile::analogIndex(const std::string& label) const {
  for (std::size_t i = 0; i < analogLabels.size(); ++i)
    if (analogLabels[i] == label) return static_cast<int>(i);
  return -1;
}

C3dFile readC3d(const std::string& path, Warnings* warnings, const C3dReadOptions& options) {
  std::vector<unsigned char> raw;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open file for reading");
    raw.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  Bytes b(path, std::move(raw));
  C3dFile file;
  file.path = path;
  b.need(0, 512, "the 512-byte C3D header block");
  const int paramBlock = b.u8(0, "header");
  if (b.u8(1, "header") != 0x50)
    b.fail(1, "not a C3D file: expected the magic byte 0x50 (80), found " + std::to_string(b.u8(1, "header")));
  if (paramBlock < 2)
    b.fail(0, "parameter section pointer is " + std::to_string(paramBlock) +
                  " (expected a 512-byte block number of at least 2)");
  const std::size_t paramStart = static_cast<std::size_t>(paramBlock - 1) * 512;
  b.need(paramStart, 4, "parameter section header");
  const int proc = b.u8(paramStart + 3, "processor type");
  if (proc != kIntel && proc != kDec && proc != kMips)
    b.fail(paramStart + 3,
           "unknown processor type " + std::to_string(proc) + " (expected 84 Intel, 85 DEC or 86 MIPS)");
  b.setProcessor(proc);
  file.processorType = proc;

  const int hPoints = b.u16(2, "header");
  const int hAnalogTotal = b.u16(4, "header");
  file.firstFrame = b.u16(6, "header");
  file.lastFrame = b.u16(8, "header");
  double scale = b.f32(12, "header");
  int dataStart = b.u16(16, "header");
  const int hAnalogPerFrame = b.u16(18, "header");
  double rate = b.f32(20, "header");

  parseParameters(b, paramStart, file, warnings, path);
  const ParamView pv{file, path};

  // POINT parameters complete or check the header.
  const auto pUsed = pv.numbers("POINT", "USED");
  if (!pUsed.empty() && asInt(pUsed[0]) != hPoints && warnings)
    warnings->push_back(path + ": POINT:USED = " + std::to_string(asInt(pUsed[0])) + " but the header (word 2) says " +
                        std::to_string(hPoints) + " points; using the header");
  const auto pScale = pv.numbers("POINT", "SCALE");
  if (scale == 0 && !pScale.empty()) scale = pScale[0];
  if (scale == 0 || !std::isfinite(scale))
    b.fail(12, "point scale is " + std::to_string(scale) +
                   " in the header and POINT:SCALE "
                   "(expected non-zero: > 0 integer storage, < 0 floating point)");
  file.pointScale = scale;
  const bool isFloat = scale < 0;
  if (!pScale.empty() && (pScale[0] < 0) != isFloat && warnings)
    warnings->push_back(path +
                        ": POINT:SCALE sign disagrees with the header scale; using the "
                        "header (" +
                        std::string(isFloat ? "floating point" : "integer") + ")");
  if (!(rate > 0)) {
    const auto pr = pv.numbers("POINT", "RATE");
    if (!pr.empty()) rate = pr[0];
  }
  if (!(rate > 0) || !std::isfinite(rate)) b.fail(20, "frame rate is not positive in the header or POINT:RATE");
  if (dataStart == 0) {
    const auto ds = pv.numbers("POINT", "DATA_START");
    if (!ds.empty()) dataStart = asInt(ds[0] < 0 ? ds[0] + 65536 : ds[0]);
  }
  if (dataStart < 2)
    b.fail(16,
           "data section pointer (header word 9) is " + std::to_string(dataStart) + " (expected a block number >= 2)");
  long nFrames = static_cast<long>(file.lastFrame) - file.firstFrame + 1;
  if (nFrames < 0)
    b.fail(8, "last frame " + std::to_string(file.lastFrame) + " is before first frame " +
                  std::to_string(file.firstFrame));
  long paramFrames = -1;
  if (const auto pf = pv.numbers("POINT", "FRAMES"); !pf.empty())
    paramFrames = asInt(pf[0] < 0 ? pf[0] + 65536 : pf[0]);
  // Analog layout.
  int nAnalog = 0;
  if (hAnalogTotal > 0) {
    if (hAnalogPerFrame <= 0 || hAnalogTotal % hAnalogPerFrame != 0)
      b.fail(4, "analog samples per frame (" + std::to_string(hAnalogTotal) +
                    ") is not a "
                    "multiple of the samples per channel (" +
                    std::to_string(hAnalogPerFrame) + ")");
    nAnalog = hAnalogTotal / hAnalogPerFrame;
  }
  file.analogSamplesPerFrame = nAnalog > 0 ? hAnalogPerFrame : 0;
  const auto aUsed = pv.numbers("ANALOG", "USED");
  if (!aUsed.empty() && asInt(aUsed[0]) != nAnalog && warnings)
    warnings->push_back(path + ": ANALOG:USED = " + std::to_string(asInt(aUsed[0])) + " but the header implies " +
                        std::to_string(nAnalog) + " channels; using the header");

  // Units and labels.
  double lengthScale = 1e-3;
  const auto units = pv.strings("POINT", "UNITS");
  if (units.empty() || trim(units[0]).empty()) {
    if (warnings && hPoints > 0) warnings->push_back(path + ": no POINT:UNITS; assuming mm");
    file.points.sourceUnits = "mm";
  } else {
    lengthScale = lengthUnitToMetres(units[0]);
    if (lengthScale == 0)
      throw InputError(pv.where("POINT", "UNITS") + quote(units[0]) +
                       " is not a known length unit (expected mm, cm or m)");
    file.points.sourceUnits = trim(units[0]);
  }
  std::vector<std::string> labels = pv.continued("POINT", "LABELS");
  if (static_cast<int>(labels.size()) < hPoints) {
    if (warnings)
      warnings->push_back(path + ": POINT:LABELS names " + std::to_string(labels.size()) + " of " +
                          std::to_string(hPoints) + " points; the others are named Point_<n>");
    for (int k = static_cast<int>(labels.size()); k < hPoints; ++k) labels.push_back("Point_" + std::to_string(k + 1));
  }
  labels.resize(static_cast<std::size_t>(hPoints));
  file.points.names = labels;
  file.points.rate = rate;
  file.points.firstFrame = file.firstFrame;

  file.analogLabels = pv.continued("ANALOG", "LABELS");
  for (int k = static_cast<int>(file.analogLabels.size()); k < nAnalog; ++k)
    file.analogLabels.push_back("Analog_" + std::to_string(k + 1));
  file.analogLabels.resize(static_cast<std::size_t>(nAnalog));
  file.analogUnits = pv.continued("ANALOG", "UNITS");
  file.analogUnits.resize(static_cast<std::size_t>(nAnalog));
  file.analogDescriptions = pv.continued("ANALOG", "DESCRIPTIONS");
  file.analogDescriptions.resize(static_cast<std::size_t>(nAnalog));

  // Analog scaling.
  std::vector<double> aScale(static_cast<std::size_t>(nAnalog), 1.0);
  std::vector<double> aOffset(static_cast<std::size_t>(nAnalog), 0.0);
  std::vector<bool> isUnsigned(static_cast<std::size_t>(nAnalog), false);
  double genScale = 1.0;
  if (nAnalog > 0) {
    const auto sc = pv.numbers("ANALOG", "SCALE");
    const auto off = pv.numbers("ANALOG", "OFFSET");
    const auto gs = pv.numbers("ANALOG", "GEN_SCALE");
    if (!sc.empty() && static_cast<int>(sc.size()) < nAnalog)
      throw InputError(pv.where("ANALOG", "SCALE") + "expected " + std::to_string(nAnalog) +
                       " values (one per channel), found " + std::to_string(sc.size()));
    if (!off.empty() && static_cast<int>(off.size()) < nAnalog)
      throw InputError(pv.where("ANALOG", "OFFSET") + "expected " + std::to_string(nAnalog) +
                       " values (one per channel), found " + std::to_string(off.size()));
    if (!gs.empty()) genScale = gs[0];
    const auto fmtS = pv.strings("ANALOG", "FORMAT");
    for (int c = 0; c < nAnalog; ++c) {
      if (!sc.empty()) aScale[c] = sc[c];
      if (!off.empty()) aOffset[c] = off[c];
      std::string f;
      if (fmtS.size() == 1)
        f = fmtS[0];
      else if (static_cast<int>(fmtS.size()) == nAnalog)
        f = fmtS[c];
      else if (!fmtS.empty())
        throw InputError(pv.where("ANALOG", "FORMAT") + "expected 1 or " + std::to_string(nAnalog) + " values, found " +
                         std::to_string(fmtS.size()));
      f = upper(trim(f));
      if (!f.empty() && f != "SIGNED" && f != "UNSIGNED")
        throw InputError(pv.where("ANALOG", "FORMAT") + quote(f) + " (expected SIGNED or UNSIGNED)");
      isUnsigned[c] = f == "UNSIGNED";
      if (isUnsigned[c] && aOffset[c] < 0) aOffset[c] += 65536;  // offsets are unsigned too
    }
    const auto ar = pv.numbers("ANALOG", "RATE");
    file.analogRate = rate * hAnalogPerFrame;
    if (!ar.empty() && std::abs(ar[0] - file.analogRate) > 1e-3 * file.analogRate && warnings)
      warnings->push_back(path + ": ANALOG:RATE = " + std::to_string(ar[0]) +
                          " Hz but frame "
                          "rate x samples per frame = " +
                          std::to_string(file.analogRate) + " Hz; using the latter (it is what the data block holds)");
  }

  // Data block.
  const std::size_t word = isFloat ? 4 : 2;
  const std::size_t frameBytes =
      (4 * static_cast<std::size_t>(hPoints) + static_cast<std::size_t>(hAnalogTotal)) * word;
  const std::size_t dataAt = static_cast<std::size_t>(dataStart - 1) * 512;
  auto fits = [&](long frames) {
    return frames >= 0 && dataAt <= b.size() && frameBytes * static_cast<std::size_t>(frames) <= b.size() - dataAt;
  };
  // The header's last frame is a 16-bit word: files longer than 65535 frames, and some
  // writers (the Optotrak example claims frames 1-1149 and holds 29), get it wrong. POINT:FRAMES
  // is the standard repair when it is what the data block actually holds.
  if (paramFrames >= 0 && paramFrames != nFrames) {
    const bool headerCapped = file.lastFrame == 65535 && paramFrames > nFrames;
    if ((headerCapped || !fits(nFrames)) && fits(paramFrames)) {
      if (warnings && !headerCapped)
        warnings->push_back(path + ": header frames " + std::to_string(file.firstFrame) + "-" +
                            std::to_string(file.lastFrame) + " (" + std::to_string(nFrames) +
                            " frames) do not fit in the data block; repaired: using POINT:FRAMES = " +
                            std::to_string(paramFrames) + ", which does");
      nFrames = paramFrames;
      file.lastFrame = static_cast<int>(file.firstFrame + nFrames - 1);
    } else if (warnings) {
      warnings->push_back(path + ": POINT:FRAMES = " + std::to_string(paramFrames) + " disagrees with the header (" +
                          std::to_string(nFrames) + " frames); using the header");
    }
  }
  if (!fits(nFrames) && dataAt <= b.size() && frameBytes > 0 && (b.size() - dataAt) % frameBytes == 0) {
    // The data block ends exactly on a frame boundary, short of the frame count (header and
    // POINT:FRAMES of the Optotrak example both say 1149 frames; the file holds 29 whole
    // frames). The writer stopped after whole frames: use them, with a warning. A file that
    // ends inside a frame is truncated and is an error below.
    const long whole = static_cast<long>((b.size() - dataAt) / frameBytes);
    if (warnings)
      warnings->push_back(path + ": header and POINT:FRAMES claim " + std::to_string(nFrames) +
                          " frames but the data block ends after " + std::to_string(whole) +
                          " whole frames; repaired: using those " + std::to_string(whole));
    nFrames = whole;
    file.lastFrame = static_cast<int>(file.firstFrame + nFrames - 1);
  }
  const std::size_t F = static_cast<std::size_t>(nFrames);
  if (!fits(nFrames)) {
    const std::size_t complete = dataAt > b.size() || frameBytes == 0 ? 0 : (b.size() - dataAt) / frameBytes;
    b.fail(std::min(b.size(), dataAt + complete * frameBytes),
           "truncated data block: " + std::to_string(F) + " frames of " + std::to_string(frameBytes) +
               " bytes from byte " + std::to_string(dataAt) + " need " + std::to_string(dataAt + frameBytes * F) +
               " bytes, the file has " + std::to_string(b.size()) + " (only " + std::to_string(complete) +
               " complete frames)");
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double absScale = std::abs(scale);
  file.points.frames.assign(F, Eigen::Matrix3Xd(3, hPoints));
  file.points.times.resize(static_cast<Eigen::Index>(F));
  file.residuals.resize(hPoints, static_cast<Eigen::Index>(F));
  const Eigen::Index nSamples = static_cast<Eigen::Index>(F) * file.analogSamplesPerFrame;
  file.analogs.resize(nAnalog, nSamples);
  for (std::size_t f = 0; f < F; ++f) {
    std::size_t o = dataAt + f * frameBytes;
    file.points.times[static_cast<Eigen::Index>(f)] =
        (static_cast<double>(file.firstFrame) - 1 + static_cast<double>(f)) / rate;
    Eigen::Matrix3Xd& pos = file.points.frames[f];
    for (int p = 0; p < hPoints; ++p) {
      double xyz[3], w;
      if (isFloat) {
        for (int k = 0; k < 3; ++k) xyz[k] = b.f32raw(o + 4 * k);
        w = b.f32raw(o + 12);
      } else {
        for (int k = 0; k < 3; ++k) xyz[k] = static_cast<std::int16_t>(b.u16raw(o + 2 * k)) * scale;
        w = static_cast<std::int16_t>(b.u16raw(o + 6));
      }
      o += 4 * word;
      if (!(w >= 0) || !std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) {
        pos.col(p).setConstant(nan);
        file.residuals(p, static_cast<Eigen::Index>(f)) = -1;
      } else {
        pos.col(p) << xyz[0] * lengthScale, xyz[1] * lengthScale, xyz[2] * lengthScale;
        const int iw = asInt(std::min(w, 65535.0));  // a float residual word of any size
        file.residuals(p, static_cast<Eigen::Index>(f)) = (iw & 0xFF) * absScale;
      }
    }
    for (int s = 0; s < file.analogSamplesPerFrame; ++s) {
      const Eigen::Index col = static_cast<Eigen::Index>(f) * file.analogSamplesPerFrame + s;
      for (int c = 0; c < nAnalog; ++c) {
        double v;
        if (isFloat) {
          v = b.f32raw(o);
        } else {
          const std::uint16_t u = b.u16raw(o);
          v = isUnsigned[c] ? static_cast<double>(u) : static_cast<double>(static_cast<std::int16_t>(u));
        }
        o += word;
        if (!std::isfinite(v))
          b.fail(o - word, "analog channel " + file.analogLabels[c] + " sample " + std::to_string(col) +
                               " is not a finite number");
        file.analogs(c, col) = (v - aOffset[c]) * aScale[c] * genScale;
      }
    }
  }
  if (options.computeForcePlates) computeForcePlates(file, pv, lengthScale, options, warnings);
  readEvents(file, pv);
  return file;
}

}  // namespace rea::io
