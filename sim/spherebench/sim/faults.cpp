#include "spherebench/sim/faults.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/number_text.h"
#include "spherebench/sim/scenario_fields.h"

namespace sb::sim {
namespace {

using fields::increasing_times_s;
using fields::list_item;
using fields::map_items;
using fields::non_negative;
using fields::positive;

std::string fmt(double v) { return format_shortest(v); }

TimeNs to_ns(double t_s) { return static_cast<TimeNs>(std::llround(t_s * 1e9)); }

std::string times(const std::vector<double>& t) {
  std::string s = "[";
  for (std::size_t i = 0; i < t.size(); ++i) s += (i ? ", " : "") + fmt(t[i]);
  return s + "]";
}

// Index of the first stamp ≥ t_ns; `what` names the fault for the error when there is none.
std::size_t first_at_or_after(const std::vector<TimeNs>& stamps, TimeNs t_ns, const std::string& what) {
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), t_ns);
  if (it == stamps.end()) {
    throw InputError("faults: " + what + ": t = " + fmt(static_cast<double>(t_ns) * 1e-9) +
                     " s is after the last sample or frame (" +
                     (stamps.empty() ? std::string("none") : fmt(static_cast<double>(stamps.back()) * 1e-9) + " s") +
                     "; expected a time inside the sequence)");
  }
  return static_cast<std::size_t>(it - stamps.begin());
}

void parse_imu(const YamlNode& node, ImuFaults& f) {
  if (!node.open_section({"duplicate_at_s", "out_of_order_at_s", "nan_at_s", "gaps", "saturation"})) return;
  if (node.has("duplicate_at_s")) f.duplicate_at_s = increasing_times_s(node.child("duplicate_at_s"));
  if (node.has("out_of_order_at_s")) f.out_of_order_at_s = increasing_times_s(node.child("out_of_order_at_s"));
  if (node.has("nan_at_s")) f.nan_at_s = increasing_times_s(node.child("nan_at_s"));
  if (node.has("gaps")) {
    for (const YamlNode& g : map_items(node.child("gaps"), "{at_s, duration_s}", {"at_s", "duration_s"})) {
      ImuGapFault gap{non_negative(g.child("at_s"), "seconds"), positive(g.child("duration_s"), "seconds")};
      if (!f.gaps.empty() && !(gap.at_s >= f.gaps.back().at_s + f.gaps.back().duration_s)) {
        g.child("at_s").fail("expected gaps in time order, each after the end of the previous one (" +
                             fmt(f.gaps.back().at_s + f.gaps.back().duration_s) + " s), got " +
                             g.child("at_s").shown());
      }
      f.gaps.push_back(gap);
    }
  }
  if (node.has("saturation")) {
    const YamlNode s = node.child("saturation");
    if (s.open_section({"gyro_radps", "accel_mps2"})) {
      if (s.has("gyro_radps")) f.gyro_range_radps = non_negative(s.child("gyro_radps"), "rad/s (0: no clip)");
      if (s.has("accel_mps2")) f.accel_range_mps2 = non_negative(s.child("accel_mps2"), "m/s^2 (0: no clip)");
    }
  }
}

void parse_camera(const YamlNode& c, std::size_t n_cameras, CameraFaults& f) {
  c.expect_map();
  c.open_section({"camera", "dropped_at_s", "dead", "black_at_s", "saturated_at_s", "delay_s"});
  f.camera = c.child("camera").as_int_in(0, static_cast<int>(n_cameras) - 1);
  if (c.has("dropped_at_s")) f.dropped_at_s = increasing_times_s(c.child("dropped_at_s"));
  if (c.has("black_at_s")) f.black_at_s = increasing_times_s(c.child("black_at_s"));
  if (c.has("saturated_at_s")) f.saturated_at_s = increasing_times_s(c.child("saturated_at_s"));
  if (c.has("delay_s")) {
    const YamlNode d = c.child("delay_s");
    f.delay_s = d.as_double();
    if (!(std::abs(f.delay_s) <= 1.0)) d.fail("expected an undeclared offset within ±1 s, got " + d.shown());
  }
  if (c.has("dead")) {
    for (const YamlNode& s : map_items(c.child("dead"), "{from_s, to_s}", {"from_s", "to_s"})) {
      TimeSpan span{non_negative(s.child("from_s"), "seconds"), non_negative(s.child("to_s"), "seconds")};
      if (!(span.to_s >= span.from_s)) {
        s.child("to_s").fail("expected to_s >= from_s (" + fmt(span.from_s) + "), got " + s.child("to_s").shown());
      }
      if (!f.dead.empty() && !(span.from_s > f.dead.back().to_s)) {
        s.child("from_s").fail("expected spans in time order, after the previous one's to_s (" +
                               fmt(f.dead.back().to_s) + "), got " + s.child("from_s").shown());
      }
      f.dead.push_back(span);
    }
  }
}

std::string axis_name(int i) { return i < 3 ? std::string("gyro ") + "xyz"[i] : std::string("accel ") + "xyz"[i - 3]; }

}  // namespace

bool ImuFaults::any() const {
  return !duplicate_at_s.empty() || !out_of_order_at_s.empty() || !nan_at_s.empty() || !gaps.empty() ||
         gyro_range_radps > 0.0 || accel_range_mps2 > 0.0;
}

bool Faults::any() const {
  if (imu.any()) return true;
  for (const CameraFaults& c : cameras) {
    if (!c.dropped_at_s.empty() || !c.black_at_s.empty() || !c.saturated_at_s.empty() || !c.dead.empty() ||
        c.delay_s != 0.0) {
      return true;
    }
  }
  return false;
}

const CameraFaults* Faults::camera(int k) const {
  for (const CameraFaults& c : cameras) {
    if (c.camera == k) return &c;
  }
  return nullptr;
}

void parse_faults(const YamlNode& node, std::size_t n_cameras, Faults* faults) {
  if (!node.open_section({"imu", "cameras"})) return;
  if (node.has("imu")) parse_imu(node.child("imu"), faults->imu);
  if (node.has("cameras")) {
    const YamlNode list = node.child("cameras");
    if (!list.raw().IsSequence()) list.fail("expected a list of {camera: k, …}, got " + list.shown());
    for (std::size_t i = 0; i < list.raw().size(); ++i) {
      const YamlNode c = list_item(list, i);
      CameraFaults f;
      parse_camera(c, n_cameras, f);
      if (faults->camera(f.camera)) {
        c.child("camera").fail("camera " + std::to_string(f.camera) +
                               " has a second entry (expected one entry per camera)");
      }
      faults->cameras.push_back(f);
    }
    std::sort(faults->cameras.begin(), faults->cameras.end(),
              [](const CameraFaults& a, const CameraFaults& b) { return a.camera < b.camera; });
  }
}

std::string format_faults(const Faults& f) {
  std::ostringstream os;
  os << "faults:\n"
     << "  imu:\n"
     << "    duplicate_at_s: " << times(f.imu.duplicate_at_s) << "\n"
     << "    out_of_order_at_s: " << times(f.imu.out_of_order_at_s) << "\n"
     << "    nan_at_s: " << times(f.imu.nan_at_s) << "\n"
     << "    gaps: [";
  for (std::size_t i = 0; i < f.imu.gaps.size(); ++i) {
    os << (i ? ", " : "") << "{at_s: " << fmt(f.imu.gaps[i].at_s) << ", duration_s: " << fmt(f.imu.gaps[i].duration_s)
       << "}";
  }
  os << "]\n"
     << "    saturation: {gyro_radps: " << fmt(f.imu.gyro_range_radps) << ", accel_mps2: " << fmt(f.imu.accel_range_mps2)
     << "}\n";
  if (f.cameras.empty()) {
    os << "  cameras: []\n";
  } else {
    os << "  cameras:\n";
    for (const CameraFaults& c : f.cameras) {
      os << "    - camera: " << c.camera << "\n"
         << "      dropped_at_s: " << times(c.dropped_at_s) << "\n"
         << "      black_at_s: " << times(c.black_at_s) << "\n"
         << "      saturated_at_s: " << times(c.saturated_at_s) << "\n"
         << "      delay_s: " << fmt(c.delay_s) << "\n"
         << "      dead: [";
      for (std::size_t i = 0; i < c.dead.size(); ++i) {
        os << (i ? ", " : "") << "{from_s: " << fmt(c.dead[i].from_s) << ", to_s: " << fmt(c.dead[i].to_s) << "}";
      }
      os << "]\n";
    }
  }
  return os.str();
}

std::vector<ImuSample> apply_imu_faults(const std::vector<ImuSample>& measured, const ImuFaults& f,
                                        std::vector<FaultEvent>* events) {
  const std::size_t n = measured.size();
  std::vector<TimeNs> stamps(n);
  for (std::size_t i = 0; i < n; ++i) stamps[i] = measured[i].t_ns;
  std::vector<char> gap(n, 0), nan(n, 0), dup(n, 0), swap(n, 0);
  auto add = [&](const char* kind, TimeNs t, std::string detail) {
    events->push_back(FaultEvent{"imu0", kind, t, std::move(detail)});
  };
  for (const ImuGapFault& g : f.gaps) {
    const std::size_t i0 = first_at_or_after(stamps, to_ns(g.at_s), "imu.gaps.at_s");
    const TimeNs end = to_ns(g.at_s + g.duration_s);
    std::size_t i = i0;
    for (; i < n && stamps[i] < end; ++i) gap[i] = 1;
    add("gap", stamps[i0], fmt(g.duration_s * 1e3) + " ms: " + std::to_string(i - i0) + " samples not written");
  }
  auto mark = [&](const std::vector<double>& at, std::vector<char>& flag, const char* what, const char* kind,
                  const char* detail) {
    for (const double t : at) {
      const std::size_t i = first_at_or_after(stamps, to_ns(t), what);
      if (gap[i]) {
        throw InputError(std::string("faults: ") + what + ": the sample at " + fmt(t) +
                         " s lies in a gap (expected a time outside imu.gaps)");
      }
      flag[i] = 1;
      add(kind, stamps[i], detail);
    }
  };
  mark(f.duplicate_at_s, dup, "imu.duplicate_at_s", "duplicate", "row written twice with the same stamp");
  mark(f.nan_at_s, nan, "imu.nan_at_s", "nan", "the six readings written as nan");
  mark(f.out_of_order_at_s, swap, "imu.out_of_order_at_s", "out_of_order",
       "this sample and the next written in swapped order");
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (swap[i] && (gap[i + 1] || swap[i + 1])) {
      throw InputError("faults: imu.out_of_order_at_s: the sample after " +
                       fmt(static_cast<double>(stamps[i]) * 1e-9) +
                       " s is in a gap or swapped itself (expected out-of-order pairs apart)");
    }
  }
  if (n > 0 && swap[n - 1]) {
    throw InputError("faults: imu.out_of_order_at_s: the last sample has no successor to swap with");
  }

  long clipped = 0;
  TimeNs first_clipped = -1;
  int first_axis = 0;
  auto process = [&](ImuSample s) {
    if (f.gyro_range_radps > 0.0 || f.accel_range_mps2 > 0.0) {
      bool any = false;
      for (int a = 0; a < 6; ++a) {
        double& v = a < 3 ? s.gyro_radps[a] : s.accel_mps2[a - 3];
        const double r = a < 3 ? f.gyro_range_radps : f.accel_range_mps2;
        if (r > 0.0 && std::abs(v) > r) {
          v = std::copysign(r, v);
          if (!any && first_clipped < 0) {
            first_clipped = s.t_ns;
            first_axis = a;
          }
          any = true;
        }
      }
      clipped += any ? 1 : 0;
    }
    return s;
  };
  const double qnan = std::numeric_limits<double>::quiet_NaN();
  std::vector<ImuSample> out;
  out.reserve(n + f.duplicate_at_s.size());
  auto emit = [&](std::size_t i) {
    ImuSample s = process(measured[i]);
    if (nan[i]) {
      s.gyro_radps = Vec3::Constant(qnan);
      s.accel_mps2 = Vec3::Constant(qnan);
    }
    out.push_back(s);
    if (dup[i]) out.push_back(s);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (gap[i]) continue;
    if (swap[i]) {
      emit(i + 1);
      emit(i);
      ++i;
      continue;
    }
    emit(i);
  }
  if (clipped > 0) {
    add("saturation", first_clipped,
        std::to_string(clipped) + " samples clipped (gyro ±" + fmt(f.gyro_range_radps) + " rad/s; accel ±" +
            fmt(f.accel_range_mps2) + " m/s^2; 0: none); the first on " + axis_name(first_axis));
  }
  std::stable_sort(events->begin(), events->end(),
                   [](const FaultEvent& a, const FaultEvent& b) { return a.t_ns < b.t_ns; });
  return out;
}

std::vector<FrameFault> camera_frame_faults(const CameraFaults* f, const std::vector<TimeNs>& stamps) {
  std::vector<FrameFault> out(stamps.size(), FrameFault::none);
  if (!f) return out;
  const std::string cam = "cameras[camera " + std::to_string(f->camera) + "].";
  auto set = [&](std::size_t i, FrameFault fault, const std::string& what) {
    if (out[i] != FrameFault::none && out[i] != fault) {
      throw InputError("faults: " + cam + what + ": the frame stamped " +
                       fmt(static_cast<double>(stamps[i]) * 1e-9) + " s is already " + to_string(out[i]) +
                       " (expected one fault per frame)");
    }
    out[i] = fault;
  };
  for (const TimeSpan& s : f->dead) {
    for (std::size_t i = 0; i < stamps.size(); ++i) {
      if (stamps[i] >= to_ns(s.from_s) && stamps[i] <= to_ns(s.to_s)) set(i, FrameFault::dead, "dead");
    }
  }
  auto at = [&](const std::vector<double>& times_s, FrameFault fault, const char* key) {
    for (const double t : times_s) set(first_at_or_after(stamps, to_ns(t), cam + key), fault, key);
  };
  at(f->dropped_at_s, FrameFault::dropped, "dropped_at_s");
  at(f->black_at_s, FrameFault::black, "black_at_s");
  at(f->saturated_at_s, FrameFault::saturated, "saturated_at_s");
  return out;
}

const char* to_string(FrameFault f) {
  switch (f) {
    case FrameFault::none: return "none";
    case FrameFault::dropped: return "dropped";
    case FrameFault::dead: return "dead";
    case FrameFault::black: return "black";
    case FrameFault::saturated: return "saturated";
  }
  return "?";
}

void write_faults_csv(const std::filesystem::path& file, const std::vector<FaultEvent>& events) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(file.string() + ": cannot open file for writing");
  out << "# sensor, kind, t_ns, detail\n";
  for (const FaultEvent& e : events) out << e.sensor << ',' << e.kind << ',' << e.t_ns << ',' << e.detail << '\n';
  out.close();
  if (!out) throw InputError(file.string() + ": write failed");
}

}  // namespace sb::sim
