/* capture: the bus side of the latency harness (tools/bench/latency/README.md).
 *
 * A CAN_RAW socket on the interface, filtered in the kernel to 11-bit IDs (by default exactly
 * CompassHeading of node 0, 0x500), with SO_TIMESTAMPNS: each frame's time is the kernel's receive
 * time stamp (CLOCK_REALTIME), taken when the frame entered the receive path -- for a frame sent
 * on vcan by a local process, right when that process's write() hands it to the driver. So the
 * time stamp does not depend on when this program gets the CPU.
 *
 * Records (t_kernel_ns, can_id, heading_raw, counter) for every frame: heading_raw is
 * CompassHeading.Heading, bits 0..15 little-endian (docs/can-protocol.md), 0xFFFF when not
 * available; counter is byte 7. SO_RXQ_OVFL reports frames the socket had to drop because we
 * were too slow; they are printed at the end, so a lossy capture never passes unnoticed.
 *
 * Prints "ready" on stdout once bound, runs until SIGINT/SIGTERM, then writes the CSV and prints
 * "frames=N dropped=M". Exit status 0, 1 on a failure, 2 on bad usage.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <inttypes.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/time.h>

enum { kBatch = 256 }; /* frames per recvmmsg(): one system call drains a backlog */

struct record {
  int64_t t_ns;
  uint16_t can_id;
  uint16_t heading_raw;
  uint8_t counter;
};

static volatile sig_atomic_t g_stop = 0;

static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

static void usage(void) {
  fprintf(stderr,
          "usage: capture --out CSV [--iface vcan0] [--id 0x500] [--mask 0x7FF]\n"
          "  records the kernel time stamp, ID and CompassHeading.Heading of every 11-bit frame\n"
          "  with (ID & mask) == (id & mask) until SIGINT/SIGTERM\n");
  exit(2);
}

int main(int argc, char** argv) {
  const char* out_path = NULL;
  const char* iface = "vcan0";
  unsigned long id = 0x500;
  unsigned long mask = CAN_SFF_MASK;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--out") && v) {
      out_path = v, ++i;
    } else if (!strcmp(a, "--iface") && v) {
      iface = v, ++i;
    } else if (!strcmp(a, "--id") && v) {
      id = strtoul(v, NULL, 0), ++i;
    } else if (!strcmp(a, "--mask") && v) {
      mask = strtoul(v, NULL, 0), ++i;
    } else {
      usage();
    }
  }
  if (!out_path || id > CAN_SFF_MASK || mask > CAN_SFF_MASK) usage();

  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) {
    perror("capture: socket(PF_CAN)");
    return 1;
  }
  /* Standard IDs only: the mask includes the EFF and RTR flags, so a 29-bit frame or a remote
   * request with the same low bits does not match. run.py's interleaved flood gives each DUT
   * its own ID (0x500 + n) and captures them all with mask 0x7F0. */
  const struct can_filter filter = {.can_id = (canid_t)(id & mask),
                                    .can_mask = (canid_t)mask | CAN_EFF_FLAG | CAN_RTR_FLAG};
  const int one = 1;
  /* A large receive buffer: a flood through the null forwarder is thousands of frames a second
   * while we share one CPU with it. SO_RCVBUFFORCE (root, as inside UML) passes rmem_max. */
  const int rcvbuf = 8 * 1024 * 1024;
  if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof filter) != 0 ||
      setsockopt(s, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) != 0 ||
      setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0) {
    perror("capture: setsockopt");
    return 1;
  }
  if (setsockopt(s, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) != 0)
    setsockopt(s, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  /* Wake up now and then, so that a signal arriving just before recvmmsg() cannot hang us. */
  const struct timeval tv = {.tv_sec = 0, .tv_usec = 200000};
  setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);

  struct sockaddr_can addr;
  memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = (int)if_nametoindex(iface);
  if (addr.can_ifindex == 0) {
    fprintf(stderr, "capture: no interface %s\n", iface);
    return 1;
  }
  if (bind(s, (struct sockaddr*)&addr, sizeof addr) != 0) {
    perror("capture: bind");
    return 1;
  }

  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal; /* no SA_RESTART: a signal ends the blocking receive */
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  printf("ready\n");
  fflush(stdout);

  size_t cap = 65536, count = 0;
  struct record* recs = malloc(cap * sizeof *recs);
  if (!recs) {
    perror("capture: malloc");
    return 1;
  }
  static struct can_frame frames[kBatch];
  static char controls[kBatch][CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(uint32_t))];
  static struct iovec iov[kBatch];
  static struct mmsghdr msgs[kBatch];
  uint32_t dropped = 0;
  while (!g_stop) {
    for (int i = 0; i < kBatch; ++i) {
      iov[i] = (struct iovec){.iov_base = &frames[i], .iov_len = sizeof frames[i]};
      memset(&msgs[i], 0, sizeof msgs[i]);
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
      msgs[i].msg_hdr.msg_control = controls[i];
      msgs[i].msg_hdr.msg_controllen = sizeof controls[i];
    }
    const int n = recvmmsg(s, msgs, kBatch, MSG_WAITFORONE, NULL);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;
      perror("capture: recvmmsg");
      return 1;
    }
    for (int i = 0; i < n; ++i) {
      int64_t t_ns = -1;
      for (struct cmsghdr* c = CMSG_FIRSTHDR(&msgs[i].msg_hdr); c;
           c = CMSG_NXTHDR(&msgs[i].msg_hdr, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SCM_TIMESTAMPNS) {
          struct timespec ts;
          memcpy(&ts, CMSG_DATA(c), sizeof ts);
          t_ns = (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
          memcpy(&dropped, CMSG_DATA(c), sizeof dropped); /* a running total */
        }
      }
      const struct can_frame* f = &frames[i];
      if (count == cap) {
        cap *= 2;
        struct record* grown = realloc(recs, cap * sizeof *recs);
        if (!grown) {
          perror("capture: realloc");
          return 1;
        }
        recs = grown;
      }
      recs[count++] = (struct record){
          .t_ns = t_ns,
          .can_id = (uint16_t)(f->can_id & CAN_SFF_MASK),
          // Cast the whole conditional: its type is int (gcc -Wconversion under sanitizers).
          .heading_raw = (uint16_t)(f->can_dlc >= 2 ? (f->data[0] | (f->data[1] << 8)) : 0xFFFF),
          .counter = (uint8_t)(f->can_dlc >= 8 ? f->data[7] : 0xFF)};
    }
  }

  FILE* out = fopen(out_path, "w");
  if (!out) {
    perror("capture: open --out");
    return 1;
  }
  fprintf(out, "t_kernel_ns,can_id,heading_raw,counter\n");
  for (size_t i = 0; i < count; ++i)
    fprintf(out, "%" PRId64 ",%u,%u,%u\n", recs[i].t_ns, recs[i].can_id, recs[i].heading_raw,
            recs[i].counter);
  if (fclose(out) != 0) {
    perror("capture: write --out");
    return 1;
  }
  printf("frames=%zu dropped=%" PRIu32 "\n", count, dropped);
  fflush(stdout);
  free(recs);
  close(s);
  return 0;
}
