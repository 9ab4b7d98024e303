/* null_forwarder: the floor of the latency harness (tools/bench/latency/README.md).
 *
 * The least a serial-to-CAN gateway can do: read the serial line, and for every complete line
 * send one CompassHeading frame (ID 0x500, 8 bytes) at once. It parses only the heading field
 * (the text between the first and second comma) and copies it into Heading (bits 0..15,
 * little-endian, 0.01 deg, docs/can-protocol.md), so that run.py matches its frames to the
 * feeder's lines exactly as it does the gateway's; every other byte is fixed. No checksum, no
 * validation, no timers, no buffering beyond one read(): whatever time the gateway takes above
 * this program's, measured in the same run, is the gateway's own.
 *
 * usage: null_forwarder --serial PATH [--can vcan0] [--id 0x500]
 * Runs until the serial side hangs up (the feeder closes the pty) or a signal ends it.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>

static void usage(void) {
  fprintf(stderr, "usage: null_forwarder --serial PATH [--can vcan0] [--id 0x500]\n");
  exit(2);
}

/* The heading of an NMEA-style line: the field after the first comma, in 0.01 deg; -1 if the
 * line has none. */
static long heading_raw(const char* line, size_t len) {
  const char* comma = memchr(line, ',', len);
  if (!comma) return -1;
  char* end = NULL;
  const double deg = strtod(comma + 1, &end);
  if (end == comma + 1) return -1;
  const long raw = lround(deg * 100.0);
  return raw >= 0 && raw < 36000 ? raw : -1;
}

int main(int argc, char** argv) {
  const char* serial = NULL;
  const char* iface = "vcan0";
  unsigned long id = 0x500;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--serial") && v) {
      serial = v, ++i;
    } else if (!strcmp(a, "--can") && v) {
      iface = v, ++i;
    } else if (!strcmp(a, "--id") && v) {
      id = strtoul(v, NULL, 0), ++i;
    } else {
      usage();
    }
  }
  if (!serial || id > CAN_SFF_MASK) usage();

  const int fd = open(serial, O_RDWR | O_NOCTTY);
  if (fd < 0) {
    perror("null_forwarder: open serial");
    return 1;
  }
  struct termios t;
  if (tcgetattr(fd, &t) == 0) {
    cfmakeraw(&t);
    tcsetattr(fd, TCSANOW, &t);
  }

  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) {
    perror("null_forwarder: socket(PF_CAN)");
    return 1;
  }
  /* Send only: an empty filter list, so that no received frame ever queues up on this socket. */
  setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, NULL, 0);
  struct sockaddr_can addr;
  memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = (int)if_nametoindex(iface);
  if (addr.can_ifindex == 0 || bind(s, (struct sockaddr*)&addr, sizeof addr) != 0) {
    fprintf(stderr, "null_forwarder: cannot bind to %s\n", iface);
    return 1;
  }

  /* Pitch 0, Roll 0, Magnetic, not compensated, level assumed, SensorState Ok: a plausible
   * CompassHeading. Only Heading (bytes 0-1) and Counter (byte 7) change. */
  struct can_frame frame;
  memset(&frame, 0, sizeof frame);
  frame.can_id = (canid_t)id;
  frame.can_dlc = 8;
  uint8_t counter = 0;

  char buf[8192];
  size_t have = 0;
  unsigned long send_errors = 0;
  for (;;) {
    const ssize_t n = read(fd, buf + have, sizeof buf - have);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break; /* EOF or EIO: the feeder closed its side */
    have += (size_t)n;
    size_t start = 0;
    for (;;) {
      char* nl = memchr(buf + start, '\n', have - start);
      if (!nl) break;
      const size_t len = (size_t)(nl - (buf + start));
      const long raw = heading_raw(buf + start, len);
      start += len + 1;
      if (raw < 0) continue;
      frame.data[0] = (uint8_t)(raw & 0xFF);
      frame.data[1] = (uint8_t)(raw >> 8);
      frame.data[7] = counter;
      counter = counter == 254 ? 0 : (uint8_t)(counter + 1); /* 255 means not available */
      if (write(s, &frame, sizeof frame) != (ssize_t)sizeof frame) ++send_errors;
    }
    memmove(buf, buf + start, have - start);
    have -= start;
    if (have == sizeof buf) have = 0; /* a line longer than the buffer: not a compass line */
  }
  if (send_errors) fprintf(stderr, "null_forwarder: %lu frames not sent\n", send_errors);
  return 0;
}
