/* Only this host talks on the control channels.
 *
 * LCM's udpm sockets are bound to 0.0.0.0:port, so a unicast datagram from another machine
 * to the host's LAN address (or a multicast one routed to it) reaches them. lcm_local_lock()
 * attaches a classic BPF socket filter to every IPv4 UDP socket of the process (LCM's
 * receive and send sockets, found through /proc/self/fd) that accepts a datagram only if
 * its IPv4 source address is 127.0.0.0/8 or one of this host's own addresses (getifaddrs at
 * the call). The kernel drops a datagram arriving from outside that claims a local or
 * loopback source (martian source, unless net.ipv4.conf.*.accept_local=1), so what passes
 * was sent on this host. No privilege is needed. Call it after every lcm_subscribe (LCM
 * creates its receive socket at the first subscription). */
#ifndef LCM_LOCAL_H
#define LCM_LOCAL_H
#ifdef __cplusplus
extern "C" {
#endif
/* Returns the number of sockets locked (>= 1), or -1 with one line in err. */
int lcm_local_lock(char *err, int errlen);
#ifdef __cplusplus
}
#endif
#endif
