/* Only this host talks on the control channels.
 *
 * LCM's udpm sockets are bound to 0.0.0.0:port, so a unicast datagram from another machine
 * to the host's LAN address (or a multicast one routed to it) reaches them. lcm_local_lock()
 * attaches a classic BPF socket filter to every IPv4 UDP socket of the process (LCM's
 * receive and send sockets, found through /proc/self/fd) that accepts a datagram only if
 * this host sent it: it arrived on the loopback device, or it is a multicast copy the IP
 * stack looped back from a real device (packet type PACKET_LOOPBACK), or its IPv4 source
 * address is 127.0.0.0/8 or one of this host's own addresses (getifaddrs at the call).
 * Nothing from outside enters lo or is marked looped back, and the kernel drops a datagram
 * arriving from outside that claims a local or loopback source (martian source, unless
 * net.ipv4.conf.*.accept_local=1), so what passes was sent on this host. The first two
 * cover a host whose only IPv4 address is lo's 127.0.0.1: its multicast carries source
 * 0.0.0.0 (lcm_local.c). No privilege is needed.
 *
 * Use: lcm_local_arm() before lcm_create, so each LCM socket gets the filter before it is
 * bound (lcm_local.c interposes bind(); a datagram queued between bind and a later attach
 * would otherwise still be delivered), then lcm_local_lock() after every lcm_subscribe to
 * check that the sockets are there and filtered. */
#ifndef LCM_LOCAL_H
#define LCM_LOCAL_H
#ifdef __cplusplus
extern "C" {
#endif
/* Builds the filter from this host's addresses and filters every IPv4 UDP socket bound
 * from now on. */
void lcm_local_arm(void);
/* Attaches the filter to every IPv4 UDP socket open now. Returns the number of sockets locked, or -1 with one line in err if fewer than
 * min_sockets were found (an LCM that opened its receive socket later would stay open) or
 * a filter could not be attached. */
int lcm_local_lock(int min_sockets, char *err, int errlen);
#ifdef __cplusplus
}
#endif
#endif
