#include "loader/plugin_probe.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/dll/shared_library.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>
#include <type_traits>

#include "loader/plugin_registry.hpp"

namespace astromic::plugins {

namespace fs = std::filesystem;

namespace {

// Little-endian-agnostic enough: writer and reader are the same binary.
class Writer {
 public:
  template <class T>
  void raw(const T& value) {
    out_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void text(const std::string& s) {
    raw(static_cast<std::uint32_t>(s.size()));
    out_ += s;
  }
  void value(const ParameterValue& v) {
    raw(static_cast<std::uint8_t>(v.index()));
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, std::string>) {
            text(x);
          } else if constexpr (std::is_same_v<T, std::vector<double>>) {
            raw(static_cast<std::uint32_t>(x.size()));
            for (double d : x) raw(d);
          } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
            raw(static_cast<std::uint32_t>(x.size()));
            for (const auto& s : x) text(s);
          } else {
            raw(x);
          }
        },
        v);
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  template <class T>
  bool raw(T& value) {
    if (in_.size() - pos_ < sizeof(T)) return false;
    std::memcpy(&value, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool text(std::string& s) {
    std::uint32_t n = 0;
    if (!raw(n) || in_.size() - pos_ < n) return false;
    s.assign(in_, pos_, n);
    pos_ += n;
    return true;
  }
  bool value(ParameterValue& v) {
    std::uint8_t index = 0;
    if (!raw(index)) return false;
    switch (index) {
      case 0: {
        bool b = false;
        if (!raw(b)) return false;
        v = b;
        return true;
      }
      case 1: {
        std::int64_t i = 0;
        if (!raw(i)) return false;
        v = i;
        return true;
      }
      case 2: {
        double d = 0;
        if (!raw(d)) return false;
        v = d;
        return true;
      }
      case 3: {
        std::string s;
        if (!text(s)) return false;
        v = std::move(s);
        return true;
      }
      case 4: {
        std::uint32_t n = 0;
        if (!raw(n) || n > (in_.size() - pos_) / sizeof(double)) return false;
        std::vector<double> x(n);
        for (auto& d : x)
          if (!raw(d)) return false;
        v = std::move(x);
        return true;
      }
      case 5: {
        std::uint32_t n = 0;
        if (!raw(n) || n > in_.size() - pos_) return false;
        std::vector<std::string> x(n);
        for (auto& s : x)
          if (!text(s)) return false;
        v = std::move(x);
        return true;
      }
      default:
        return false;
    }
  }
  bool at_end() const { return pos_ == in_.size(); }

 private:
  const std::string& in_;
  std::size_t pos_ = 0;
};

void write_optional_double(Writer& w, const std::optional<double>& x) {
  w.raw(static_cast<std::uint8_t>(x.has_value()));
  if (x) w.raw(*x);
}

bool read_optional_double(Reader& r, std::optional<double>& x) {
  std::uint8_t has = 0;
  if (!r.raw(has)) return false;
  if (!has) return true;
  double d = 0;
  if (!r.raw(d)) return false;
  x = d;
  return true;
}

// Runs in the child: everything the library's code does happens here.
// Message: 'R' + reason, or 'D' + descriptor.
std::string probe_in_child(const fs::path& file) {
  boost::dll::shared_library* library = nullptr;
  try {
    library = new boost::dll::shared_library(
        file.string(), boost::dll::load_mode::rtld_local | boost::dll::load_mode::rtld_now);
  } catch (const std::exception& e) {
    return std::string("R") + "cannot be loaded: " + e.what();
  }
  const auto& abi = library->get<const PluginAbi>("astromic_plugin_abi");
  if (std::string diff = compare_abi(abi, current_abi()); !diff.empty()) {
    return "RABI mismatch: " + diff;
  }
  const PluginEntry* entry = nullptr;
  try {
    entry = library->get<const PluginEntry*()>("astromic_plugin_entry")();
  } catch (const std::exception& e) {
    return std::string("Rits entry function threw: ") + e.what();
  } catch (...) {
    return "Rits entry function threw a non-standard exception";
  }
  if (!entry || !entry->create || entry->descriptor.name.empty()) {
    return "Rits entry has no name or no factory";
  }
  return "D" + encode_descriptor(entry->descriptor);
}

void write_all(int fd, const std::string& data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

std::string signal_name(int signal) {
  const char* name = strsignal(signal);
  return std::to_string(signal) + (name ? std::string(", ") + name : std::string());
}

}  // namespace

std::string encode_descriptor(const PluginDescriptor& d) {
  Writer w;
  w.text(d.name);
  w.raw(static_cast<std::int32_t>(d.kind));
  w.text(d.version);
  w.text(d.description);
  w.raw(static_cast<std::uint32_t>(d.parameters.size()));
  for (const ParameterSpec& p : d.parameters) {
    w.text(p.name);
    w.raw(static_cast<std::int32_t>(p.type));
    w.text(p.unit);
    w.raw(static_cast<std::uint8_t>(p.default_value.has_value()));
    if (p.default_value) w.value(*p.default_value);
    write_optional_double(w, p.minimum);
    write_optional_double(w, p.maximum);
    w.raw(static_cast<std::uint32_t>(p.choices.size()));
    for (const auto& c : p.choices) w.text(c);
    w.text(p.description);
    w.raw(static_cast<std::uint8_t>(p.required));
  }
  return std::move(w.bytes());
}

bool decode_descriptor(const std::string& bytes, PluginDescriptor& d) {
  Reader r(bytes);
  std::int32_t kind = 0;
  std::uint32_t count = 0;
  if (!r.text(d.name) || !r.raw(kind) || !r.text(d.version) || !r.text(d.description) ||
      !r.raw(count) || kind < 0 || kind > static_cast<int>(PluginKind::solver) ||
      count > bytes.size()) {
    return false;
  }
  d.kind = static_cast<PluginKind>(kind);
  d.parameters.resize(count);
  for (ParameterSpec& p : d.parameters) {
    std::int32_t type = 0;
    std::uint8_t has_default = 0, required = 0;
    std::uint32_t choices = 0;
    if (!r.text(p.name) || !r.raw(type) || !r.text(p.unit) || !r.raw(has_default)) return false;
    if (type < 0 || type > static_cast<int>(ParameterType::string_array)) return false;
    p.type = static_cast<ParameterType>(type);
    if (has_default) {
      ParameterValue v;
      if (!r.value(v)) return false;
      p.default_value = std::move(v);
    }
    if (!read_optional_double(r, p.minimum) || !read_optional_double(r, p.maximum) ||
        !r.raw(choices) || choices > bytes.size()) {
      return false;
    }
    p.choices.resize(choices);
    for (auto& c : p.choices)
      if (!r.text(c)) return false;
    if (!r.text(p.description) || !r.raw(required)) return false;
    p.required = required != 0;
  }
  return r.at_end();
}

namespace {

// What the child sends, in order, for each library k: 'S' k when it starts
// loading it, then 'P' k size payload. A library started and never finished
// is the one that crashed, exited or hung.
void send_start(int fd, std::uint32_t k) {
  write_all(fd, std::string("S") + std::string(reinterpret_cast<const char*>(&k), sizeof(k)));
}

void send_payload(int fd, std::uint32_t k, const std::string& payload) {
  const std::uint32_t size = static_cast<std::uint32_t>(payload.size());
  write_all(fd, std::string("P") + std::string(reinterpret_cast<const char*>(&k), sizeof(k)) +
                    std::string(reinterpret_cast<const char*>(&size), sizeof(size)) + payload);
}

[[noreturn]] void run_child(int fd, const std::vector<fs::path>& files, std::size_t first) {
  // Its own process group, so a timeout also ends whatever the library's
  // code started; _exit, so nothing of the parent's runs at the end.
  setpgid(0, 0);
  for (std::size_t k = first; k < files.size(); ++k) {
    send_start(fd, static_cast<std::uint32_t>(k));
    std::string payload;
    try {
      payload = probe_in_child(files[k]);
    } catch (...) {
      payload = "Rthrew while being read";
    }
    send_payload(fd, static_cast<std::uint32_t>(k), payload);
  }
  ::close(fd);
  _exit(0);
}

void apply_payload(ProbeResult& r, const std::string& payload) {
  if (payload.empty()) {
    r.reason = "sent nothing; refused";
  } else if (payload[0] == 'R') {
    r.reason = payload.substr(1);
  } else if (payload[0] != 'D' || !decode_descriptor(payload.substr(1), r.descriptor)) {
    r.reason = "sent an unreadable descriptor; refused";
  }
}

}  // namespace

std::vector<ProbeResult> probe_libraries(const std::vector<fs::path>& files,
                                         std::chrono::milliseconds timeout) {
  std::vector<ProbeResult> results(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) results[i].file = files[i];
  // One child reads the libraries one after the other; when one of them
  // takes the child down (or hangs), a new child goes on after it.
  std::size_t next = 0;
  while (next < files.size()) {
    // Buffered output would be written twice by a child that exits normally.
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) {
      for (std::size_t k = next; k < files.size(); ++k)
        results[k].reason = std::string("cannot be read: pipe: ") + std::strerror(errno);
      break;
    }
    const pid_t pid = fork();
    if (pid < 0) {
      for (std::size_t k = next; k < files.size(); ++k)
        results[k].reason = std::string("cannot be read: fork: ") + std::strerror(errno);
      ::close(fds[0]);
      ::close(fds[1]);
      break;
    }
    if (pid == 0) {
      ::close(fds[0]);
      run_child(fds[1], files, next);
    }
    setpgid(pid, pid);  // also here: no race with the child's own call
    ::close(fds[1]);

    std::string data;
    std::size_t parsed = 0;
    long current = -1;  // started, not finished
    auto started_at = std::chrono::steady_clock::now();
    bool timed_out = false;
    while (true) {
      // Frames received so far.
      while (true) {
        if (parsed + 1 + sizeof(std::uint32_t) > data.size()) break;
        std::uint32_t k = 0;
        std::memcpy(&k, data.data() + parsed + 1, sizeof(k));
        if (data[parsed] == 'S') {
          current = k;
          started_at = std::chrono::steady_clock::now();
          parsed += 1 + sizeof(k);
          continue;
        }
        std::uint32_t size = 0;
        if (parsed + 1 + 2 * sizeof(k) > data.size()) break;
        std::memcpy(&size, data.data() + parsed + 1 + sizeof(k), sizeof(size));
        if (parsed + 1 + 2 * sizeof(k) + size > data.size()) break;
        if (k < results.size()) {
          apply_payload(results[k], data.substr(parsed + 1 + 2 * sizeof(k), size));
        }
        parsed += 1 + 2 * sizeof(k) + size;
        current = -1;
        next = static_cast<std::size_t>(k) + 1;
      }
      const auto left = timeout - std::chrono::duration_cast<std::chrono::milliseconds>(
                                      std::chrono::steady_clock::now() - started_at);
      if (left.count() <= 0) {
        timed_out = true;
        break;
      }
      pollfd poll_fd{fds[0], POLLIN, 0};
      const int ready = poll(&poll_fd, 1, static_cast<int>(left.count()));
      if (ready < 0 && errno == EINTR) continue;
      if (ready < 0) break;
      if (ready == 0) continue;  // the timeout is checked above
      char buffer[4096];
      const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
      if (n > 0) {
        data.append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        break;  // end of file: the child is done, or gone
      }
    }
    if (timed_out) {
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
    }
    ::close(fds[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (current < 0 && timed_out && next < files.size()) current = static_cast<long>(next);
    if (current < 0) {
      if (next < files.size()) {
        // Gone between two libraries (should not happen): go on after them.
        results[next].reason = "was not read (the reading process ended); refused";
        ++next;
      }
      continue;
    }
    ProbeResult& r = results[static_cast<std::size_t>(current)];
    r.hostile = true;
    if (timed_out) {
      std::ostringstream seconds;
      seconds << timeout.count() / 1000.0;
      r.reason = "did not finish loading within " + seconds.str() +
                 " s (its initialisation code hangs?); refused, the process was killed";
    } else if (WIFSIGNALED(status)) {
      r.reason = "crashed while loading (signal " + signal_name(WTERMSIG(status)) +
                 ", in its initialisation code); refused";
    } else {
      r.reason = "ended the process while loading (exit status " +
                 std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                 ", in its initialisation code); refused";
    }
    next = static_cast<std::size_t>(current) + 1;
  }
  return results;
}

}  // namespace astromic::plugins
