//! Live view (feature `live`): the recorder's topics streamed to the Foxglove app over the
//! SDK's WebSocket server as they are logged.

use std::fmt;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use foxglove::websocket::{Capability, ChannelView, Client, ServerListener};
use foxglove::{Context, SinkId, WebSocketServer, WebSocketServerHandle};

use super::{RecordError, topics};

/// Where a [`LiveServer`] listens.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LiveOptions {
    /// The interface, `127.0.0.1` by default: only this machine can connect. `0.0.0.0`
    /// serves every interface (anyone who reaches the port sees the run).
    pub host: String,
    /// The TCP port, 8765 by default (the Foxglove app's default); 0 picks a free one
    /// ([`LiveServer::port`] says which).
    pub port: u16,
    /// The server's name, shown by the app.
    pub name: String,
}

impl Default for LiveOptions {
    fn default() -> Self {
        Self { host: "127.0.0.1".to_owned(), port: 8765, name: "hull".to_owned() }
    }
}

/// Wants the meshes again for the clients that subscribe to them: the mesh of a body goes
/// out once, when it is first recorded, and a viewer connecting later would never get it.
struct MeshRequests(Arc<Mutex<Vec<SinkId>>>);

impl ServerListener for MeshRequests {
    fn on_subscribe(&self, client: Client, channel: ChannelView) {
        if channel.topic() == topics::MESH
            && let Some(sink) = client.sink_id()
        {
            self.0.lock().unwrap_or_else(PoisonError::into_inner).push(sink);
        }
    }
}

/// What a server and the recorders streaming to it share.
struct Shared {
    context: Arc<Context>,
    mesh_requests: Arc<Mutex<Vec<SinkId>>>,
    /// A recorder streams now (one at a time: their topics would collide).
    busy: AtomicBool,
    /// `None` once stopped.
    handle: Mutex<Option<WebSocketServerHandle>>,
}

impl Shared {
    fn handle(&self) -> std::sync::MutexGuard<'_, Option<WebSocketServerHandle>> {
        self.handle.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn stop(&self) {
        if let Some(handle) = self.handle().take() {
            handle.stop().wait_blocking();
        }
    }
}

/// Foxglove's WebSocket server, serving the topics of the [`Recorder`](super::Recorder)s
/// made with [`Recorder::live`](super::Recorder::live) or
/// [`Recorder::with_live`](super::Recorder::with_live), one after another, while it runs.
/// In the Foxglove app: *Open connection* → *Foxglove WebSocket* → [`LiveServer::url`], or
/// open [`LiveServer::app_url`]. The server's clock is the simulation time of the last
/// recorded step.
///
/// The server runs on a tokio runtime of the SDK's own threads; it stops when this is
/// dropped or [`LiveServer::stop`]ped.
pub struct LiveServer {
    shared: Arc<Shared>,
    host: String,
    port: u16,
    app_url: String,
}

impl LiveServer {
    /// Starts serving. Fails with [`RecordError::Foxglove`] if the port is taken, and with
    /// [`RecordError::InvalidOption`] inside an async runtime (the SDK's blocking start
    /// cannot run there).
    pub fn start(options: LiveOptions) -> Result<Self, RecordError> {
        if tokio::runtime::Handle::try_current().is_ok() {
            return Err(RecordError::InvalidOption {
                name: "live",
                reason: "cannot start from inside an async (tokio) runtime; start the server from a plain thread",
            });
        }
        let context = Context::new();
        let mesh_requests = Arc::new(Mutex::new(Vec::new()));
        let handle = WebSocketServer::new()
            .name(options.name)
            .bind(options.host.clone(), options.port)
            .capabilities([Capability::Time])
            .listener(Arc::new(MeshRequests(Arc::clone(&mesh_requests))))
            .context(&context)
            .start_blocking()?;
        let (port, app_url) = (handle.port(), handle.app_url().to_string());
        let shared =
            Arc::new(Shared { context, mesh_requests, busy: AtomicBool::new(false), handle: Mutex::new(Some(handle)) });
        Ok(Self { shared, host: options.host, port, app_url })
    }

    /// The port it listens on.
    pub fn port(&self) -> u16 {
        self.port
    }

    /// `ws://host:port`, what the Foxglove app connects to.
    pub fn url(&self) -> String {
        format!("ws://{}:{}", self.host, self.port)
    }

    /// A link that opens the Foxglove app connected to this server.
    pub fn app_url(&self) -> &str {
        &self.app_url
    }

    /// Clients connected now.
    pub fn client_count(&self) -> usize {
        self.shared.handle().as_ref().map_or(0, WebSocketServerHandle::client_count)
    }

    /// Stops serving and waits for the server's tasks to end (dropping it does the same).
    pub fn stop(self) {
        self.shared.stop();
    }

    /// The recorder's link: its context, and the server's clock. One at a time.
    pub(super) fn link(&self) -> Result<Link, RecordError> {
        if self.shared.busy.swap(true, Ordering::AcqRel) {
            return Err(RecordError::LiveServerBusy);
        }
        self.shared.mesh_requests.lock().unwrap_or_else(PoisonError::into_inner).clear();
        Ok(Link { shared: Arc::clone(&self.shared) })
    }
}

impl Drop for LiveServer {
    fn drop(&mut self) {
        self.shared.stop();
    }
}

impl fmt::Debug for LiveServer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LiveServer").field("url", &self.url()).field("clients", &self.client_count()).finish()
    }
}

/// A recorder's hold on a server.
pub(super) struct Link {
    shared: Arc<Shared>,
}

impl Link {
    pub(super) fn context(&self) -> Arc<Context> {
        Arc::clone(&self.shared.context)
    }

    /// After a recorded step: sets the server's clock to the step's time, and returns the
    /// clients that subscribed to the meshes since the last step (to send them the meshes).
    pub(super) fn after_step(&self, nanos: u64) -> Vec<SinkId> {
        if let Some(handle) = self.shared.handle().as_ref() {
            handle.broadcast_time(nanos);
        }
        std::mem::take(&mut *self.shared.mesh_requests.lock().unwrap_or_else(PoisonError::into_inner))
    }
}

impl Drop for Link {
    fn drop(&mut self) {
        self.shared.busy.store(false, Ordering::Release);
    }
}
