// nfqueue_delay: holds every packet of one netfilter queue for a fixed time,
// then accepts it, in arrival order: a one-way delay injected below DDS where
// the kernel has no sch_netem. Feed it with, inside a test's namespace,
//
//   iptables -A OUTPUT -o eth0 -p udp -j NFQUEUE --queue-num N
//
// and start it first (packets queued with no listener are dropped):
//
//   nfqueue_delay --queue N --delay-ms D
//
// It runs at SCHED_FIFO priority 50 where allowed (a wire does not wait for
// a busy host's scheduler), prints "ready" once bound to the queue, and on
// SIGINT/SIGTERM accepts
// everything it still holds, prints how many packets it delayed and exits 0.
// Exit 2 on a bad argument, 1 if the queue cannot be bound (root needed).
// Only packet metadata is copied from the kernel; verdicts are issued later,
// by packet id, oldest first, so the delay keeps the order.
// <arpa/inet.h> before the kernel headers, or both define struct in_addr.
#include <arpa/inet.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <string>

namespace {

volatile sig_atomic_t stop_requested = 0;

void onStop(int) { stop_requested = 1; }

std::int64_t monotonicNs() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

struct Held {
  std::uint32_t id;
  std::int64_t due_ns;
};

struct Queue {
  std::int64_t delay_ns = 0;
  std::deque<Held> held;
  long delayed = 0;
};

int onPacket(nfq_q_handle*, nfgenmsg*, nfq_data* data, void* context) {
  auto* queue = static_cast<Queue*>(context);
  const nfqnl_msg_packet_hdr* header = nfq_get_msg_packet_hdr(data);
  if (header != nullptr) queue->held.push_back({ntohl(header->packet_id), monotonicNs() + queue->delay_ns});
  return 0;
}

/// Accepts the held packets due by `now_ns` (all of them if `all`).
void release(nfq_q_handle* handle, Queue& queue, std::int64_t now_ns, bool all) {
  while (!queue.held.empty() && (all || queue.held.front().due_ns <= now_ns)) {
    nfq_set_verdict(handle, queue.held.front().id, NF_ACCEPT, 0, nullptr);
    queue.held.pop_front();
    ++queue.delayed;
  }
}

int usage(const char* why) {
  std::fprintf(stderr, "nfqueue_delay: %s\nusage: nfqueue_delay --queue N --delay-ms D (N 0..65535, D 0..1000)\n", why);
  return 2;
}

bool parseNumber(const char* text, double low, double high, double& value) {
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text, &end);
  return errno == 0 && end != text && *end == '\0' && value >= low && value <= high;
}

}  // namespace

int main(int argc, char** argv) {
  double queue_number = -1, delay_ms = -1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--queue") {
      if (!parseNumber(argv[i + 1], 0, 65535, queue_number)) return usage("--queue: expected an integer 0..65535");
    } else if (flag == "--delay-ms") {
      if (!parseNumber(argv[i + 1], 0, 1000, delay_ms)) return usage("--delay-ms: expected a number 0..1000");
    } else {
      return usage(("unknown argument '" + flag + "'").c_str());
    }
  }
  if (argc % 2 == 0 || queue_number < 0 || delay_ms < 0) return usage("both --queue and --delay-ms are needed");

  Queue queue;
  queue.delay_ns = static_cast<std::int64_t>(delay_ms * 1e6);
  nfq_handle* library = nfq_open();
  if (library == nullptr) {
    std::perror("nfqueue_delay: nfq_open");
    return 1;
  }
  nfq_q_handle* handle =
      nfq_create_queue(library, static_cast<std::uint16_t>(queue_number), &onPacket, &queue);
  if (handle == nullptr || nfq_set_mode(handle, NFQNL_COPY_META, 0) < 0) {
    std::fprintf(stderr, "nfqueue_delay: cannot bind queue %d (root needed, or the queue is taken)\n",
                 static_cast<int>(queue_number));
    nfq_close(library);
    return 1;
  }
  nfq_set_queue_maxlen(handle, 65536);
  sched_param priority{};
  priority.sched_priority = 50;
  const bool fifo = sched_setscheduler(0, SCHED_FIFO, &priority) == 0;
  signal(SIGINT, onStop);
  signal(SIGTERM, onStop);
  std::printf("ready (%s)\n", fifo ? "SCHED_FIFO 50" : "normal scheduling: the delays may overshoot on a busy host");
  std::fflush(stdout);

  const int fd = nfq_fd(library);
  alignas(nlmsghdr) char buffer[65536];
  while (!stop_requested) {
    std::int64_t wait_ns = 100'000'000;
    if (!queue.held.empty()) wait_ns = std::max<std::int64_t>(0, queue.held.front().due_ns - monotonicNs());
    const timespec wait{static_cast<time_t>(wait_ns / 1'000'000'000), static_cast<long>(wait_ns % 1'000'000'000)};
    pollfd ready{fd, POLLIN, 0};
    if (ppoll(&ready, 1, &wait, nullptr) > 0) {
      const ssize_t got = recv(fd, buffer, sizeof(buffer), MSG_DONTWAIT);
      if (got > 0) nfq_handle_packet(library, buffer, static_cast<int>(got));
    }
    release(handle, queue, monotonicNs(), false);
  }
  release(handle, queue, 0, true);
  std::printf("delayed %ld packets by %g ms\n", queue.delayed, delay_ms);
  nfq_destroy_queue(handle);
  nfq_close(library);
  return 0;
}
