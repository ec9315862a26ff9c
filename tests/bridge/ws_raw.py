"""A deliberately crude WebSocket client for the bridge tests that need to misbehave (a stalled
reader, a 16 MiB frame, a wrong subprotocol, a wrong token, abrupt disconnects): the bytes of
RFC 6455 written by hand, so that the test controls every one of them. The well-behaved
client of the tests is a real one (live_client.mjs: @foxglove/ws-protocol over ws)."""
import base64
import json
import os
import socket
import struct


class Closed(Exception):
    """The server closed the connection (code and reason when it sent a close frame)."""

    def __init__(self, code=None, reason=""):
        super().__init__(f"closed: {code} {reason}")
        self.code, self.reason = code, reason


def handshake(port, path="/", protocols=("foxglove.websocket.v1",), headers=(), rcvbuf=None, timeout=10.0):
    """(socket, status code, response headers {lower name: value}, body bytes after the head).
    rcvbuf: a small receive buffer, set before connecting (a stalled reader fills it at once)."""
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    if rcvbuf:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
    s.settimeout(timeout)
    s.connect(("127.0.0.1", port))
    key = base64.b64encode(os.urandom(16)).decode()
    lines = [f"GET {path} HTTP/1.1", f"Host: 127.0.0.1:{port}", "Upgrade: websocket", "Connection: Upgrade",
             f"Sec-WebSocket-Key: {key}", "Sec-WebSocket-Version: 13"]
    if protocols:
        lines.append("Sec-WebSocket-Protocol: " + ", ".join(protocols))
    lines += list(headers)
    s.sendall(("\r\n".join(lines) + "\r\n\r\n").encode())
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = s.recv(4096)
        if not chunk:
            break
        data += chunk
    head, _, rest = data.partition(b"\r\n\r\n")
    status_line, *header_lines = head.decode(errors="replace").split("\r\n")
    status = int(status_line.split()[1]) if len(status_line.split()) > 1 else 0
    response = {}
    for line in header_lines:
        name, _, value = line.partition(":")
        response[name.strip().lower()] = value.strip()
    if status != 101:  # the rest is the body (Content-Length of it)
        want = int(response.get("content-length", "0"))
        while len(rest) < want:
            chunk = s.recv(4096)
            if not chunk:
                break
            rest += chunk
    return s, status, response, rest


def frame(payload, opcode=0x1):
    """A client frame (masked, as RFC 6455 requires of clients)."""
    mask = os.urandom(4)
    n = len(payload)
    head = bytes([0x80 | opcode])
    if n < 126:
        head += bytes([0x80 | n])
    elif n < 65536:
        head += bytes([0x80 | 126]) + struct.pack(">H", n)
    else:
        head += bytes([0x80 | 127]) + struct.pack(">Q", n)
    return head + mask + _mask(payload, mask)


def _mask(payload, mask):
    """payload XOR the repeated 4-byte mask (as one big integer: fast for a 16 MiB frame too)."""
    n, pad = len(payload), -len(payload) % 4
    m = int.from_bytes(mask * ((n + pad) // 4), "little")
    p = int.from_bytes(payload + b"\0" * pad, "little")
    return (p ^ m).to_bytes(n + pad, "little")[:n]


def send_json(s, obj):
    s.sendall(frame(json.dumps(obj).encode()))


class Reader:
    """Server frames from a socket, with what was read past the handshake."""

    def __init__(self, s, pending=b""):
        self.s, self.buf = s, pending

    def _need(self, n):
        while len(self.buf) < n:
            chunk = self.s.recv(1 << 16)
            if not chunk:
                raise Closed()
            self.buf += chunk

    def next(self):
        """(opcode, payload) of the next data message (fragments joined); pings are answered; Closed on
        a close frame."""
        message_opcode, parts = None, []
        while True:
            self._need(2)
            opcode, n, self.buf_fin = self.buf[0] & 0x0F, self.buf[1] & 0x7F, bool(self.buf[0] & 0x80)
            at = 2
            if n == 126:
                self._need(4)
                n, at = struct.unpack(">H", self.buf[2:4])[0], 4
            elif n == 127:
                self._need(10)
                n, at = struct.unpack(">Q", self.buf[2:10])[0], 10
            self._need(at + n)
            payload, self.buf = self.buf[at:at + n], self.buf[at + n:]
            if opcode == 0x8:
                code = struct.unpack(">H", payload[:2])[0] if len(payload) >= 2 else None
                raise Closed(code, payload[2:].decode(errors="replace"))
            if opcode == 0x9:
                self.s.sendall(frame(payload, 0xA))
                continue
            if opcode in (0x0, 0x1, 0x2):
                message_opcode = message_opcode if opcode == 0x0 else opcode
                parts.append(payload)
                if self.buf_fin:
                    return message_opcode, b"".join(parts)

    def next_json(self, op=None):
        """The next text frame's JSON (of that op, when given; binary frames skipped)."""
        while True:
            opcode, payload = self.next()
            if opcode == 0x1:
                doc = json.loads(payload)
                if op is None or doc.get("op") == op:
                    return doc

    def next_client_error(self):
        """The next status about this client's own input (events of the set skipped)."""
        while True:
            doc = self.next_json("status")
            if doc.get("id") == "client-error":
                return doc
