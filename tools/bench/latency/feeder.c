/* feeder: the compass side of the latency harness (tools/bench/latency/README.md).
 *
 * Opens a pseudo-terminal pair, publishes the slave's path (stdout, and optionally a symlink)
 * for the device under test, waits until the DUT has opened it and run.py says "go", then
 * writes HMR3000 `$PTNTHPR` sentences (valid checksum) at a fixed rate or flat out (flood).
 * A flood uses blocking write()s of --chunk lines, so once the pty's buffer is full the feeder
 * writes exactly as fast as the DUT reads: its write rate is the DUT's throughput.
 *
 * Every line is identifiable from the CAN frame that carries it: line `seq` has the heading
 * (seq mod 36000) * 0.01 deg, which the gateway passes through unchanged (no calibration, pitch
 * and roll 0) into CompassHeading.Heading (raw unit 0.01 deg). The matcher in run.py pairs a
 * frame with the last line of that heading written before the frame.
 *
 * For every line it records CLOCK_REALTIME (the clock of the kernel's SO_TIMESTAMPNS) just
 * before write() and just after it returns. Latency is measured from the first one: on a single
 * CPU the reader may be woken and run (and even send its frame) before write() returns to us.
 * The CSV (first_seq,lines,t_before_ns,t_after_ns: one row per write()) is written at the end
 * so that no file I/O disturbs the run.
 *
 * Protocol with run.py, one line each on stdout: "pty PATH", "attached", then for every line
 * read from stdin one burst of --seconds and "done first_seq=.. lines=N t_first_ns=..
 * t_last_ns=..". The CSV is written when stdin closes. Exit status 0, 1 on a failure or when
 * the reader went away (message on stderr), 2 on bad usage.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <poll.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

enum {
  kHeadingSteps = 36000, /* 0.01 deg steps in a full circle: lines stay identifiable */
  kMaxChunk = 256        /* lines per write() in a flood, at most */
};

/* One write(): lines first_seq .. first_seq + lines - 1, and the clock around it. */
struct write_rec {
  uint64_t first_seq;
  uint32_t lines;
  int64_t before_ns;
  int64_t after_ns;
};

static void usage(void) {
  fprintf(stderr,
          "usage: feeder --out CSV (--rate HZ | --flood) [--seconds S] [--link PATH]\n"
          "              [--chunk N] [--attach-timeout S] [--no-wait]\n"
          "  --rate HZ          lines per second on an absolute schedule (CLOCK_MONOTONIC)\n"
          "  --flood            write lines back to back; the pty's buffer paces us\n"
          "  --chunk N          lines per write() in a flood (default 64, at most 256)\n"
          "  --seconds S        how long to feed (default 10)\n"
          "  --link PATH        also make PATH a symlink to the pty slave\n"
          "  --attach-timeout S give up if nobody opens the slave within S s (default 30)\n"
          "  --no-wait          start as soon as the slave is opened (no \"go\" on stdin)\n");
  exit(2);
}

static int64_t now_ns(clockid_t clock) {
  struct timespec ts;
  clock_gettime(clock, &ts);
  return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

/* Formats line `seq` into buf and returns its length. */
static size_t format_line(char* buf, size_t size, uint64_t seq) {
  const unsigned raw = (unsigned)(seq % kHeadingSteps);
  char body[64];
  const int n = snprintf(body, sizeof body, "PTNTHPR,%u.%02u,N,0.0,N,0.0,N", raw / 100, raw % 100);
  unsigned char sum = 0;
  for (int i = 0; i < n; ++i)
    sum ^= (unsigned char)body[i];
  return (size_t)snprintf(buf, size, "$%s*%02X\r\n", body, sum);
}

/* The master reports POLLHUP while no process has the slave open. */
static int reader_attached(int master) {
  struct pollfd p = {.fd = master, .events = POLLOUT, .revents = 0};
  if (poll(&p, 1, 0) < 0) return 0;
  return (p.revents & POLLHUP) == 0;
}

static int write_all(int fd, const char* buf, size_t len) {
  while (len > 0) {
    const ssize_t n = write(fd, buf, len);
    if (n < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    buf += n;
    len -= (size_t)n;
  }
  return 0;
}

/* The state of a feeder across its bursts: line numbers continue from one to the next. */
struct feed {
  int master;
  int flood;
  int chunk;
  int64_t period_ns;
  double seconds;
  struct write_rec* writes;
  size_t cap; /* of writes */
  size_t n_writes;
  uint64_t lines;
};

/* One burst of `seconds`: 0 when done, 1 when the reader went away, -1 on a failure. */
static int feed_burst(struct feed* f) {
  const int64_t start_mono = now_ns(CLOCK_MONOTONIC);
  const int64_t end_mono = start_mono + (int64_t)(f->seconds * 1e9);
  /* Inside UML every system call costs tens of microseconds (clock_gettime too: no vDSO), and
   * all programs share one CPU. So a flood writes `chunk` lines per write() and reads the clock
   * twice per write, leaving the CPU to the DUT; its lines share their chunk's time stamps. */
  const int64_t end_real = now_ns(CLOCK_REALTIME) + (int64_t)(f->seconds * 1e9);
  const uint64_t first = f->lines;
  static char buf[96 * kMaxChunk];
  for (;;) {
    const uint64_t seq = f->lines;
    size_t len = 0;
    int n = 1;
    if (f->flood) {
      n = f->chunk;
    } else {
      /* An absolute schedule: a late line does not shift the ones after it. */
      const int64_t due = start_mono + (int64_t)(seq - first) * f->period_ns;
      if (due >= end_mono) return 0;
      const struct timespec ts = {.tv_sec = (time_t)(due / 1000000000),
                                  .tv_nsec = (long)(due % 1000000000)};
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
      }
    }
    if (!reader_attached(f->master)) return 1;
    if (f->n_writes == f->cap) {
      f->cap *= 2;
      struct write_rec* grown = realloc(f->writes, f->cap * sizeof *f->writes);
      if (!grown) {
        perror("feeder: realloc");
        return -1;
      }
      f->writes = grown;
    }
    for (int i = 0; i < n; ++i)
      len += format_line(buf + len, sizeof buf - len, seq + (uint64_t)i);
    const int64_t before = now_ns(CLOCK_REALTIME);
    if (write_all(f->master, buf, len) != 0) {
      perror("feeder: write");
      return 1;
    }
    const int64_t after = now_ns(CLOCK_REALTIME);
    f->writes[f->n_writes++] = (struct write_rec){seq, (uint32_t)n, before, after};
    f->lines += (uint64_t)n;
    if (f->flood && after >= end_real) return 0;
  }
}

int main(int argc, char** argv) {
  const char* out_path = NULL;
  const char* link_path = NULL;
  double rate_hz = 0.0;
  int flood = 0;
  double seconds = 10.0;
  double attach_timeout = 30.0;
  int wait_for_go = 1;
  int chunk = 64;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--out") && v) {
      out_path = v, ++i;
    } else if (!strcmp(a, "--rate") && v) {
      rate_hz = atof(v), ++i;
    } else if (!strcmp(a, "--flood")) {
      flood = 1;
    } else if (!strcmp(a, "--seconds") && v) {
      seconds = atof(v), ++i;
    } else if (!strcmp(a, "--link") && v) {
      link_path = v, ++i;
    } else if (!strcmp(a, "--attach-timeout") && v) {
      attach_timeout = atof(v), ++i;
    } else if (!strcmp(a, "--chunk") && v) {
      chunk = atoi(v), ++i;
    } else if (!strcmp(a, "--no-wait")) {
      wait_for_go = 0;
    } else {
      usage();
    }
  }
  if (!out_path || seconds <= 0 || (flood == (rate_hz > 0)) || chunk < 1 || chunk > kMaxChunk)
    usage();

  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
    perror("feeder: posix_openpt");
    return 1;
  }
  const char* slave_path = ptsname(master);
  if (!slave_path) {
    perror("feeder: ptsname");
    return 1;
  }
  /* Raw mode on the slave, as a real serial line: no echo back into our master (which we never
   * read), no CR/LF translation. Then close it: the DUT opens its own, and until it does the
   * master sees POLLHUP, which is how we know it has attached. */
  {
    const int slave = open(slave_path, O_RDWR | O_NOCTTY);
    struct termios t;
    if (slave < 0 || tcgetattr(slave, &t) != 0) {
      perror("feeder: open slave");
      return 1;
    }
    cfmakeraw(&t);
    tcsetattr(slave, TCSANOW, &t);
    close(slave);
  }
  if (link_path) {
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp%ld", link_path, (long)getpid());
    unlink(tmp);
    if (symlink(slave_path, tmp) != 0 || rename(tmp, link_path) != 0) {
      perror("feeder: symlink");
      return 1;
    }
  }
  printf("pty %s\n", slave_path);
  fflush(stdout);

  const int64_t attach_deadline = now_ns(CLOCK_MONOTONIC) + (int64_t)(attach_timeout * 1e9);
  while (!reader_attached(master)) {
    if (now_ns(CLOCK_MONOTONIC) > attach_deadline) {
      fprintf(stderr, "feeder: nobody opened %s within %.0f s\n", slave_path, attach_timeout);
      return 1;
    }
    usleep(10000);
  }
  printf("attached\n");
  fflush(stdout);

  struct feed f = {.master = master,
                   .flood = flood,
                   .chunk = chunk,
                   .period_ns = flood ? 0 : (int64_t)(1e9 / rate_hz),
                   .seconds = seconds,
                   /* Preallocated for a rate run; grown for a flood (rate not known). */
                   .cap = flood ? 4096 : (size_t)(rate_hz * seconds) + 16};
  f.writes = malloc(f.cap * sizeof *f.writes);
  if (!f.writes) {
    perror("feeder: malloc");
    return 1;
  }
  /* One burst per "go" line on stdin (run.py's interleaved floods send several); the master
   * stays open until stdin closes, so that the DUT drains what the pty still holds without
   * seeing a hang-up first. --no-wait: one burst at once. */
  int status = 0;
  char go[64];
  while (status == 0 && (!wait_for_go || fgets(go, sizeof go, stdin))) {
    const uint64_t first = f.lines;
    const size_t first_write = f.n_writes;
    status = feed_burst(&f);
    if (status < 0) return 1;
    const uint64_t n = f.lines - first;
    printf("done first_seq=%" PRIu64 " lines=%" PRIu64 " t_first_ns=%" PRId64 " t_last_ns=%" PRId64
           "%s\n",
           first, n, n ? f.writes[first_write].before_ns : 0,
           n ? f.writes[f.n_writes - 1].after_ns : 0, status ? " lost_reader=1" : "");
    fflush(stdout);
    if (!wait_for_go) break;
  }

  FILE* out = fopen(out_path, "w");
  if (!out) {
    perror("feeder: open --out");
    return 1;
  }
  /* One row per write(): a flood's lines share their write's time stamps, and a row per line
   * would be a file of tens of megabytes on UML's tmpfs (its memory) for nothing. */
  fprintf(out, "first_seq,lines,t_before_ns,t_after_ns\n");
  for (size_t i = 0; i < f.n_writes; ++i)
    fprintf(out, "%" PRIu64 ",%" PRIu32 ",%" PRId64 ",%" PRId64 "\n", f.writes[i].first_seq,
            f.writes[i].lines, f.writes[i].before_ns, f.writes[i].after_ns);
  if (fclose(out) != 0) {
    perror("feeder: write --out");
    return 1;
  }
  if (link_path) unlink(link_path);
  close(master);
  free(f.writes);
  return status;
}
