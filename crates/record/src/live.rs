//! The live view: the recording's channels served over the Foxglove WebSocket protocol (the
//! Foxglove SDK's server) while the run goes on, for the Foxglove app's "Open connection".
//!
//! What a step costs the control loop: nothing but a check when no client is subscribed (the
//! SDK's channels have no sink then, and the step is not even encoded); with a client, the
//! step's messages are encoded on the control loop's thread and queued for the server's own
//! threads, which never block the caller (a slow client's queue drops its oldest messages). A
//! client that vanishes is dropped by the server; the control loop never waits for it.
//!
//! Pacing ([`LiveOptions::min_interval`]): a robot's steps are all sent (5 a second); the
//! simulator, far faster than the robot, sends a step only once `min_interval` of wall-clock
//! time has passed since the last one sent, and every step it records still goes to the file.
//! [`LiveOptions::realtime`] instead paces the simulator to robot time (one control step per
//! `control_step_s` of wall clock), and then every step is sent.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{Context, WebSocketServer, WebSocketServerHandle};
use khepera_sim::Pose;

use crate::Error;
use crate::channels::Channels;
use crate::recorder::RecordingInfo;
use crate::step::Step;

/// Where and how a live view is served.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LiveOptions {
    /// Host to listen on (`127.0.0.1`: this machine only).
    pub host: String,
    /// Port (0: any free port, see [`Live::port`]).
    pub port: u16,
    /// At most one step per this much wall-clock time is sent (zero: every step).
    pub min_interval: Duration,
    /// Pace the run to robot time: each step waits until its robot time has passed on the
    /// wall clock since the start (the simulator as fast as the robot).
    pub realtime: bool,
}

impl Default for LiveOptions {
    fn default() -> Self {
        Self {
            host: "127.0.0.1".into(),
            port: 8765,
            min_interval: Duration::from_millis(100),
            realtime: false,
        }
    }
}

/// The clients' subscriptions, as the server reports them.
#[derive(Default)]
struct Subscriptions {
    /// Set when a client subscribes to a channel: the next step sent republishes the scene
    /// (the arena and the robot are published once, at the start, which a client connecting
    /// later never saw).
    new: AtomicBool,
    /// Subscriptions open: with none, a step costs one load of this.
    open: AtomicUsize,
}

/// Counts the subscriptions into a shared [`Subscriptions`].
struct Listener(Arc<Subscriptions>);

impl ServerListener for Listener {
    fn on_subscribe(&self, _client: Client, _channel: ChannelView) {
        self.0.open.fetch_add(1, Ordering::AcqRel);
        self.0.new.store(true, Ordering::Release);
    }

    fn on_unsubscribe(&self, _client: Client, _channel: ChannelView) {
        self.0.open.fetch_sub(1, Ordering::AcqRel);
    }
}

/// A running live view (the server stops, dropping its clients at once, when this is dropped).
pub struct Live {
    /// Keeps the context (and so the server's sink) alive.
    _context: Arc<Context>,
    server: Option<WebSocketServerHandle>,
    channels: Channels,
    subscriptions: Arc<Subscriptions>,
    min_interval: Duration,
    realtime: bool,
    /// Wall-clock time of the run's start (for `realtime`).
    started: Option<Instant>,
    /// Wall-clock time of the last step sent.
    last_sent: Option<Instant>,
}

impl Live {
    /// Starts the server for a recording described by `info`.
    pub fn start(info: &RecordingInfo<'_>, options: &LiveOptions) -> Result<Self, Error> {
        let context = Context::new();
        let subscriptions = Arc::new(Subscriptions::default());
        // Every step the view sends places the robot.
        let channels = Channels::new(&context, info, 1);
        let server = WebSocketServer::new()
            .context(&context)
            .name(format!(
                "khepera {} (seed {})",
                info.config.command.name(),
                info.config.seed
            ))
            .bind(options.host.clone(), options.port)
            .listener(Arc::new(Listener(Arc::clone(&subscriptions))))
            .start_blocking()
            .map_err(|e| Error::Live {
                addr: format!("{}:{}", options.host, options.port),
                reason: e.to_string(),
            })?;
        Ok(Self {
            _context: context,
            server: Some(server),
            channels,
            subscriptions,
            min_interval: options.min_interval,
            realtime: options.realtime,
            started: None,
            last_sent: None,
        })
    }

    /// The port the server listens on.
    pub fn port(&self) -> u16 {
        self.server.as_ref().map_or(0, WebSocketServerHandle::port)
    }

    /// Whether a client is subscribed to any channel.
    fn heard(&self) -> bool {
        self.subscriptions.open.load(Ordering::Acquire) > 0
    }

    /// The start at robot time `ns`.
    pub(crate) fn start_at(&mut self, ns: u64, pose: Option<&Pose>) {
        if self.realtime {
            self.started = Some(Instant::now());
        }
        if self.heard() {
            self.subscriptions.new.store(false, Ordering::Release);
            self.channels.arena(ns);
            self.channels.start(ns, pose);
        }
    }

    /// The learner's name from the next step on.
    pub(crate) fn name(&mut self, name: &str) {
        self.channels.name(name);
    }

    /// One step: paced when `realtime`, sent when a client listens and the interval allows
    /// (and only then encoded).
    pub(crate) fn step(&mut self, step: &Step) {
        if let Some(started) = self.started {
            let due = started + Duration::from_nanos(step.end_ns);
            let now = Instant::now();
            if due > now {
                std::thread::sleep(due - now);
            }
        }
        if !self.heard() {
            return;
        }
        let now = Instant::now();
        if self
            .last_sent
            .is_some_and(|last| now.duration_since(last) < self.min_interval)
        {
            return;
        }
        self.last_sent = Some(now);
        if self.subscriptions.new.swap(false, Ordering::AcqRel) {
            let ns = step.end_ns.saturating_sub(self.channels.step_ns());
            self.channels.arena(ns);
            self.channels.body(ns);
            self.channels.forget_rays();
        }
        self.channels.step(step);
    }
}

impl Drop for Live {
    /// Stops the server without waiting for its clients (a stuck one would hold a graceful
    /// stop for many seconds): dropping the shutdown handle aborts their tasks.
    fn drop(&mut self) {
        if let Some(server) = self.server.take() {
            drop(server.stop());
        }
    }
}
