"""Serve web/ (the page and web/pkg) on 127.0.0.1 only, with the wasm MIME type and no caching.

Usage: python3 web/serve.py [PORT]   (default 8123; PORT 0 picks a free one). It prints
`serving http://127.0.0.1:PORT/` once it listens, and stops on Ctrl-C or SIGTERM.
"""

import functools
import http.server
import os
import signal
import sys


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
        ".html": "text/html; charset=utf-8",
        ".slbm": "application/octet-stream",
    }

    def end_headers(self):
        # A rebuilt module must not meet a cached page.
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def log_message(self, fmt, *args):
        if os.environ.get("SERVE_QUIET") != "1":
            super().log_message(fmt, *args)


def main():
    port = int(sys.argv[1]) if len(sys.argv) > 1 else 8123
    root = os.path.dirname(os.path.abspath(__file__))
    if not os.path.isfile(os.path.join(root, "pkg", "shoulderlab_bg.wasm")):
        sys.exit("web/serve.py: web/pkg is not built; run web/build.sh first")
    handler = functools.partial(Handler, directory=root)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", port), handler)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    print(f"serving http://127.0.0.1:{server.server_address[1]}/", flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()


if __name__ == "__main__":
    main()
