"""The viewer's live server: meshcat's tornado/ZMQ bridge in this process, on 127.0.0.1 only.

Three defects of meshcat 0.3.2's server (``meshcat/servers/zmqserver.py``) are designed out: its
``Application.listen`` binds every interface (here: 127.0.0.1), its per-request logging to a
piped stderr hangs it (here: quiet), and a reloaded page must get the scene objects first
(here: replayed in order). Ctrl-C or SIGTERM stops the loop and closes the sockets; no
child process is started.
"""

import logging
import signal

from ..errors import UserError
from .page import pack_commands, page_html

__all__ = ["LiveServer", "serve"]

log = logging.getLogger(__name__)


def _user_error(message):
    return UserError(message)


def _pack(commands):
    return pack_commands(commands)


def _bridge(page, port):
    """The meshcat ZMQ/websocket bridge, bound to 127.0.0.1, quiet, serving our page."""
    import warnings

    import tornado.web

    with warnings.catch_warnings():    # meshcat 0.3.2 imports pyzmq's deprecated ioloop module
        warnings.simplefilter("ignore", DeprecationWarning)
        from meshcat.servers import zmqserver as mz

    class LoopbackApplication(tornado.web.Application):
        def listen(self, port, address="127.0.0.1", **kwargs):
            self.http_server = super().listen(port, address=address, **kwargs)
            return self.http_server

    class QuietWebSocket(mz.WebSocketHandler):
        def open(self):
            self.bridge.websocket_pool.add(self)
            self.bridge.send_scene(self)

        def on_close(self):
            self.bridge.websocket_pool.discard(self)

    class Page(tornado.web.RequestHandler):
        def get(self):
            self.set_header("Cache-Control", "no-store")
            self.set_header("Content-Type", "text/html; charset=utf-8")
            self.write(page)

    class Bridge(mz.ZMQWebSocketBridge):
        def make_app(self):
            return LoopbackApplication([
                (r"/static/(?:index\.html)?", Page),
                (r"/static/(.*)", mz.StaticFileHandlerNoCache,
                 {"path": mz.VIEWER_ROOT, "default_filename": mz.VIEWER_HTML}),
                (r"/", QuietWebSocket, {"bridge": self})])

        def send_scene(self, websocket):
            nodes = list(mz.walk(self.tree))        # objects first, animations last
            for data in ([n.object for n in nodes if n.object is not None]
                         + [p for n in nodes for p in n.properties]
                         + [n.transform for n in nodes if n.transform is not None]
                         + [n.animation for n in nodes if n.animation is not None]):
                websocket.write_message(data, binary=True)

    # the ZMQ command socket on a free loopback port chosen by the system
    return Bridge(zmq_url="tcp://127.0.0.1:*", host="127.0.0.1", port=port), mz


class LiveServer:
    """The scene served on ``http://127.0.0.1:PORT/static/`` by meshcat's bridge (see top).

    Construct and :meth:`run` in one thread; :meth:`stop` may be called from any thread.

    Parameters
    ----------
    title : str
    commands : list of dict
        Lowered commands (:func:`scene_commands`), stored as the scene every new page gets.
    port : int, optional
        Default: the first free port from 7000.

    Raises
    ------
    studies.errors.UserError
        The port is taken.
    """

    def __init__(self, title, commands, port=None):
        import asyncio

        loop = asyncio.new_event_loop()
        asyncio.set_event_loop(loop)
        try:
            self._bridge, mz = _bridge(page_html(title), port)
        except OSError as e:
            loop.close()
            raise _user_error(f"--port {port}: cannot listen on 127.0.0.1 ({e.strerror})") from e
        for command, data in zip(commands, _pack(commands), strict=True):
            node = mz.find_node(self._bridge.tree, [p for p in command["path"].split("/") if p])
            if command["type"] == "set_object":
                node.object = data
            else:
                node.properties.append(data)
        self.url = f"http://127.0.0.1:{self._bridge.fileserver_port}/static/"
        self._loop = self._bridge.ioloop

    def run(self):
        """Serve until :meth:`stop`, then close every socket."""
        bridge = self._bridge
        try:
            self._loop.start()
        finally:
            for websocket in list(bridge.websocket_pool):
                websocket.close()
            bridge.app.http_server.stop()
            bridge.zmq_stream.close()
            bridge.zmq_socket.close(linger=0)
            self._loop.close(all_fds=False)

    def stop(self):
        """Make :meth:`run` return (thread-safe)."""
        self._loop.add_callback(self._loop.stop)


def serve(title, commands, port=None, on_ready=None):
    """Serve the scene from the main thread until SIGINT (Ctrl-C) or SIGTERM.

    Parameters
    ----------
    title, commands, port
        As for :class:`LiveServer`.
    on_ready : callable(str), optional
        Called with the page URL once the server listens.
    """
    server = LiveServer(title, commands, port)
    loop = server._loop
    previous = {s: signal.signal(s, lambda *_: loop.add_callback_from_signal(loop.stop))
                for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        if on_ready is not None:
            on_ready(server.url)
        server.run()
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
