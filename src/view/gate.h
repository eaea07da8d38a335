#pragma once
// The viewer's front door: socnav's own accept loop before cpp-httplib, which gives every
// connection a worker thread from its first byte (8 connections sending a header byte every
// 3 s held all of them, and 1.15 GB of header lines were read into memory). Here one thread
// polls every connection until its request head is complete; a head must arrive within
// kHeadDeadline and kMaxHeadBytes, and the oldest waiting connection gives way when
// kMaxWaiting are open. Only a complete head reaches a worker, which answers it and closes
// the connection.

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

namespace socnav::view::detail {

inline constexpr std::size_t kMaxHeadBytes = 16 * 1024;
inline constexpr auto kHeadDeadline = std::chrono::seconds(5);
inline constexpr std::size_t kMaxWaiting = 4096;
inline constexpr int kWorkers = 8;
/// A client that reads its answer more slowly than this in all is dropped.
inline constexpr auto kAnswerDeadline = std::chrono::seconds(30);

/// A connection whose head has arrived: the bytes read so far, then the socket.
class GateStream : public httplib::Stream {
 public:
  /// Its waits give up when `stopping` becomes true (the viewer is asked to stop).
  GateStream(int fd, std::string head, const std::atomic<bool>& stopping);
  ~GateStream() override;
  GateStream(const GateStream&) = delete;
  GateStream& operator=(const GateStream&) = delete;

  bool is_readable() const override;
  bool is_writable() const override;
  ssize_t read(char* ptr, std::size_t size) override;
  ssize_t write(const char* ptr, std::size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override { return fd_; }

 private:
  int fd_;
  std::string head_;
  std::size_t read_ = 0;
  std::chrono::steady_clock::time_point answer_deadline_;
  const std::atomic<bool>& stopping_;
};

/// A bound, listening socket; throws socnav::Error naming the address when it cannot be.
class Listener {
 public:
  /// `port` 0 picks a free one.
  Listener(const std::string& host, int port);
  ~Listener();
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  int port() const { return port_; }
  int fd() const { return fd_; }

 private:
  int fd_ = -1, port_ = 0;
};

/// Accepts on `listener` until `should_stop` (polled at least every 100 ms) says so, and
/// hands each connection with a complete head to `answer` on one of kWorkers threads.
/// A head over kMaxHeadBytes gets 431, one late past kHeadDeadline 408, both then closed.
void run_gate(const Listener& listener, const std::function<void(GateStream&)>& answer,
              const std::function<bool()>& should_stop);

}  // namespace socnav::view::detail
