"""A threaded HTTP server on 127.0.0.1 for adapter tests (bounded: shut down when the block ends)."""

import threading
from contextlib import contextmanager
from http.server import ThreadingHTTPServer


@contextmanager
def loopback_server(handler):
    """Serves `handler` (a BaseHTTPRequestHandler class) on a free loopback port; yields its /v1 URL."""
    srv = ThreadingHTTPServer(("127.0.0.1", 0), handler)
    srv.daemon_threads, srv.block_on_close = True, False
    thread = threading.Thread(target=srv.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{srv.server_address[1]}/v1"
    finally:
        srv.shutdown()
        srv.server_close()
