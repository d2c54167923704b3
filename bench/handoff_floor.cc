// handoff-floor: what handing a control period from one process to another and back costs on this
// machine, with no fmp code in it (docs/BENCHMARKS.md "The floor of a round trip").
//
//   handoff-floor [--periods N] [--client-us C] [--server-us S]
//
// A client process and a server process (fork) take turns, as execute and robot-sim do once per
// control period: the client works C us (its control law), hands the period over, the server
// works S us (the simulation of the period) and hands it back. C + S is the period's work, the
// in-process cost of a period. Each hand-over is made in one of three ways:
//   socket  a 200-byte message over a Unix stream socketpair, blocking send and recv (the robot
//           link's transport, docs/ROBOT-RPC.md);
//   futex   a flag in shared memory and a futex wake and wait: the cheapest blocking hand-over
//           the kernel offers;
//   spin    a flag in shared memory, busy-waited on: no system call and no sleep at all;
//   yield   a flag in shared memory, the CPU yielded (sched_yield) until it turns: with both
//           processes on one CPU the peer runs at once, with no wake-up;
// with the two processes of a pair unpinned, pinned to one CPU (no wake-up across CPUs) or to two,
// and with one pair or two pairs at once (two client threads of execute, each with its own
// connection). Prints a Markdown table: the wall time of a period per pair, and its ratio to the
// period's work, which is the ratio of the link to the in-process run of one thread when C + S is
// that run's period.
#include <linux/futex.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

enum class Transport { kSocket, kFutex, kSpin, kYield };

const char* Name(Transport t) {
  switch (t) {
    case Transport::kSocket:
      return "socket";
    case Transport::kFutex:
      return "futex";
    case Transport::kSpin:
      return "spin";
    case Transport::kYield:
      return "yield";
  }
  return "?";
}

void Pin(int cpu) {
  if (cpu < 0) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  sched_setaffinity(0, sizeof set, &set);
}

// Busy work of `us` microseconds (the period's computation).
void Work(double us) {
  const auto end = Clock::now() + std::chrono::duration<double, std::micro>(us);
  while (Clock::now() < end) {
  }
}

// The shared page of a futex or spin pair: turn 0 is the client's, 1 the server's.
struct Shared {
  std::atomic<int> turn{0};
};
static_assert(sizeof(std::atomic<int>) == sizeof(int), "a futex word is an int");

void FutexWait(std::atomic<int>* word, int value) {
  syscall(SYS_futex, reinterpret_cast<int*>(word), FUTEX_WAIT, value, nullptr, nullptr, 0);
}
void FutexWake(std::atomic<int>* word) {
  syscall(SYS_futex, reinterpret_cast<int*>(word), FUTEX_WAKE, 1, nullptr, nullptr, 0);
}

// Waits until it is `mine`'s turn.
void WaitTurn(Shared* s, int mine, Transport t) {
  for (int now = s->turn.load(); now != mine; now = s->turn.load()) {
    if (t == Transport::kFutex) FutexWait(&s->turn, now);
    if (t == Transport::kYield) sched_yield();
  }
}
void GiveTurn(Shared* s, int to, Transport t) {
  s->turn.store(to);
  if (t == Transport::kFutex) FutexWake(&s->turn);
}

bool RecvAll(int fd, char* buf, size_t n) {
  for (size_t got = 0; got < n;) {
    const ssize_t r = recv(fd, buf + got, n - got, 0);
    if (r <= 0) return false;
    got += static_cast<size_t>(r);
  }
  return true;
}

constexpr size_t kMessageBytes = 200;  // a step request or reply is about this size

// One pair: forks its server, runs `periods` periods as the client and returns the wall time per
// period, us. The server's CPU is server_cpu, the client's client_cpu (-1: unpinned).
double RunPair(Transport t, int periods, double client_us, double server_us, int client_cpu, int server_cpu) {
  int sv[2] = {-1, -1};
  Shared* shared = nullptr;
  if (t == Transport::kSocket) {
    if (socketpair(AF_UNIX, SOCK_STREAM, 0, sv) != 0) std::perror("socketpair"), std::exit(3);
  } else {
    void* p = mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) std::perror("mmap"), std::exit(3);
    shared = new (p) Shared;
  }
  char buf[kMessageBytes] = {};
  const pid_t child = fork();
  if (child < 0) std::perror("fork"), std::exit(3);
  if (child == 0) {
    Pin(server_cpu);
    if (t == Transport::kSocket) {
      close(sv[0]);
      while (RecvAll(sv[1], buf, sizeof buf)) {
        Work(server_us);
        if (send(sv[1], buf, sizeof buf, MSG_NOSIGNAL) != static_cast<ssize_t>(sizeof buf)) break;
      }
    } else {
      for (int k = 0; k < periods; ++k) {
        WaitTurn(shared, 1, t);
        Work(server_us);
        GiveTurn(shared, 0, t);
      }
    }
    _exit(0);
  }
  Pin(client_cpu);
  if (t == Transport::kSocket) close(sv[1]);
  const auto start = Clock::now();
  for (int k = 0; k < periods; ++k) {
    Work(client_us);
    if (t == Transport::kSocket) {
      if (send(sv[0], buf, sizeof buf, MSG_NOSIGNAL) != static_cast<ssize_t>(sizeof buf) ||
          !RecvAll(sv[0], buf, sizeof buf))
        std::fprintf(stderr, "handoff-floor: error: the server went away\n"), std::exit(3);
    } else {
      GiveTurn(shared, 1, t);
      WaitTurn(shared, 0, t);
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (t == Transport::kSocket) close(sv[0]);
  waitpid(child, nullptr, 0);
  if (shared) munmap(shared, 4096);
  return 1e6 * seconds / periods;
}

// `pairs` pairs at once (each its own client process, as execute's worker threads each have their
// own connection), the mean wall time per period of a pair, us. Pinning: "none", "one" (each pair
// on one CPU: pair k on CPU k), "two" (a pair's client on CPU 0, its server on CPU 1).
double Run(Transport t, const std::string& pinning, int pairs, int periods, double client_us, double server_us) {
  std::vector<pid_t> kids;
  int fds[2];
  if (pipe(fds) != 0) std::perror("pipe"), std::exit(3);
  for (int k = 0; k < pairs; ++k) {
    const int client_cpu = pinning == "none" ? -1 : pinning == "one" ? k : 0;
    const int server_cpu = pinning == "none" ? -1 : pinning == "one" ? k : 1;
    const pid_t kid = fork();
    if (kid == 0) {
      close(fds[0]);
      const double us = RunPair(t, periods, client_us, server_us, client_cpu, server_cpu);
      if (write(fds[1], &us, sizeof us) != sizeof us) _exit(3);
      _exit(0);
    }
    kids.push_back(kid);
  }
  close(fds[1]);
  double sum = 0;
  for (int k = 0; k < pairs; ++k) {
    double us = 0;
    if (read(fds[0], &us, sizeof us) != sizeof us)
      std::fprintf(stderr, "handoff-floor: error: a pair failed\n"), std::exit(3);
    sum += us;
  }
  close(fds[0]);
  for (pid_t kid : kids) waitpid(kid, nullptr, 0);
  return sum / pairs;
}

}  // namespace

int main(int argc, char** argv) {
  int periods = 100000;
  double client_us = 2, server_us = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) std::fprintf(stderr, "handoff-floor: error: %s needs a value\n", a.c_str()), std::exit(1);
      return argv[++i];
    };
    if (a == "--periods") {
      periods = std::atoi(value());
    } else if (a == "--client-us") {
      client_us = std::atof(value());
    } else if (a == "--server-us") {
      server_us = std::atof(value());
    } else if (a == "-h" || a == "--help") {
      std::printf("usage: handoff-floor [--periods N] [--client-us C] [--server-us S]\n");
      return 0;
    } else {
      std::fprintf(stderr, "handoff-floor: error: unexpected argument '%s'\n", a.c_str());
      return 1;
    }
  }
  if (periods < 1 || !(client_us >= 0) || !(server_us >= 0)) {
    std::fprintf(stderr, "handoff-floor: error: --periods must be >= 1 and the work >= 0 us\n");
    return 1;
  }
  const double work = client_us + server_us;
  std::printf("work per period: client %.1f us + server %.1f us = %.1f us; %d periods per pair\n\n", client_us,
              server_us, work, periods);
  std::printf("| hand-over | pinned | pairs | wall per period of a pair (us) | / work | periods per ms, all pairs |\n");
  std::printf("| --- | --- | ---: | ---: | ---: | ---: |\n");
  struct Case {
    Transport t;
    const char* pinning;
    int pairs;
  };
  const Case cases[] = {
      {Transport::kSocket, "none", 1}, {Transport::kSocket, "one", 1}, {Transport::kSocket, "two", 1},
      {Transport::kSocket, "none", 2}, {Transport::kSocket, "one", 2}, {Transport::kFutex, "none", 1},
      {Transport::kFutex, "one", 1},   {Transport::kFutex, "two", 1},  {Transport::kFutex, "none", 2},
      {Transport::kFutex, "one", 2},   {Transport::kSpin, "two", 1},   {Transport::kSpin, "none", 2},
      {Transport::kYield, "one", 1},   {Transport::kYield, "one", 2},
  };
  for (const Case& c : cases) {
    // Two spinning pairs share 2 CPUs only by preemption: a tenth of the periods keeps it short.
    const int n = c.t == Transport::kSpin && c.pairs > 1 ? std::max(1, periods / 10) : periods;
    const double us = Run(c.t, c.pinning, c.pairs, n, client_us, server_us);
    std::printf("| %s | %s | %d | %.1f | %.2f | %.1f |\n", Name(c.t),
                std::strcmp(c.pinning, "none") == 0  ? "no"
                : std::strcmp(c.pinning, "one") == 0 ? "a pair on one CPU"
                                                     : "a pair on two CPUs",
                c.pairs, us, us / work, 1e3 * c.pairs / us);
    std::fflush(stdout);
  }
  return 0;
}
