#pragma once
// Small helpers of the benchmark harness: a JSON writer that keeps key order,
// order statistics, peak-memory probes and a watchdog that raises a cancel
// flag after a deadline.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace canny::bench {

/// A JSON value built in place: objects keep insertion order.
class Json {
public:
  static Json object() { return Json("{", "}"); }
  static Json array() { return Json("[", "]"); }

  Json& add(const std::string& key, const Json& v) { return raw(key, v.str()); }
  Json& add(const std::string& key, const std::string& v) { return raw(key, quote(v)); }
  Json& add(const std::string& key, const char* v) { return raw(key, quote(v)); }
  Json& add(const std::string& key, double v) { return raw(key, number(v)); }
  Json& add(const std::string& key, int v) { return raw(key, std::to_string(v)); }
  Json& add(const std::string& key, long v) { return raw(key, std::to_string(v)); }
  Json& add(const std::string& key, unsigned long v) { return raw(key, std::to_string(v)); }
  Json& add(const std::string& key, bool v) { return raw(key, v ? "true" : "false"); }
  Json& push(const Json& v) { return raw("", v.str()); }
  Json& push(const std::string& v) { return raw("", quote(v)); }
  Json& push(double v) { return raw("", number(v)); }
  /// A key with an already formatted JSON value (also "null").
  Json& raw(const std::string& key, const std::string& text) {
    body_ += (body_.empty() ? "" : ", ");
    if (open_ == "{") body_ += quote(key) + ": ";
    body_ += text;
    return *this;
  }
  std::string str() const { return open_ + body_ + close_; }

  static std::string number(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
  }
  static std::string quote(const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') o += '\\', o += c;
      else if (c == '\n') o += "\\n";
      else if (static_cast<unsigned char>(c) < 0x20) o += ' ';
      else o += c;
    }
    return o + "\"";
  }

private:
  Json(const char* o, const char* c) : open_(o), close_(c) {}
  std::string open_, close_, body_;
};

/// Quantile q in [0, 1] by linear interpolation between order statistics; NaN when empty.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

inline double mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

/// A field of /proc/self/status in kB (VmRSS, VmHWM); -1 when unreadable.
inline long procStatusKb(const std::string& field) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.compare(0, field.size() + 1, field + ":") == 0) return std::stol(line.substr(field.size() + 1));
  return -1;
}

/// Peak memory of one measured stretch: VmHWM is reset to the current RSS
/// through /proc/self/clear_refs ("5", Linux >= 4.0) at the start; the
/// delta is VmHWM at the end minus VmRSS at the start.
class PeakMemory {
public:
  PeakMemory() {
    std::ofstream f("/proc/self/clear_refs");
    f << "5";
    f.close();
    resetWorked_ = static_cast<bool>(f);
    rss0_ = procStatusKb("VmRSS");
  }
  long deltaKb() const { return procStatusKb("VmHWM") - rss0_; }
  bool resetWorked() const { return resetWorked_; }

private:
  long rss0_ = 0;
  bool resetWorked_ = false;
};

/// Sets `flag` after `seconds` unless destroyed first.
class Watchdog {
public:
  Watchdog(std::atomic<bool>& flag, double seconds) : flag_(flag) {
    flag_ = false;
    thread_ = std::thread([this, seconds] {
      std::unique_lock<std::mutex> lock(m_);
      if (!cv_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return done_; })) flag_ = true;
    });
  }
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> lock(m_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

private:
  std::atomic<bool>& flag_;
  std::mutex m_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

inline double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace canny::bench
