#!/usr/bin/python3
"""capture_loopback.py OUT: every frame on the loopback of the network namespace it runs in, appended raw to OUT,
until SIGTERM. Root only (a packet socket). A test looks for bytes in what went over the wire."""
import signal
import socket
import sys

ETH_P_ALL = 0x0003


def main():
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(ETH_P_ALL))
    s.bind(("lo", 0))
    s.settimeout(0.2)
    with open(sys.argv[1], "wb") as out:
        print("capturing", flush=True)
        while not stop:
            try:
                out.write(s.recv(65535))
            except socket.timeout:
                continue
    return 0


if __name__ == "__main__":
    sys.exit(main())
