//! A small static file server for the site: correct MIME types (wasm as
//! `application/wasm`) and the page's Content-Security-Policy as a header.
//!
//! Hardened for a machine on a network it does not control: at most
//! [`MAX_CONNECTIONS`] at once (more are refused with 503 at once), a
//! request head must arrive within [`HEAD_TIMEOUT`] of its first byte (a
//! slow-header client gets 408 and the close), an idle keep-alive
//! connection is closed after [`IDLE_TIMEOUT`], no path (symlinks included)
//! resolves outside the site, and the `Host` must name this machine's
//! loopback (DNS rebinding gets 421).
//!
//! Every page is framed by no one (`frame-ancestors 'none'`) and may use
//! Web Serial and WebUSB from this origin, except the embed page
//! ([`EMBED_PAGE`]): other sites may frame it ([`EMBED_FRAME_ANCESTORS`]),
//! and it may use neither.
//!
//! One thread a connection, on `std::net`, with `httparse` reading the
//! request head. A browser opens six connections at once and keeps them
//! open between requests; a pool in which a connection waits for a free
//! thread can leave a request unread for as long as another connection idles
//! (tiny_http 0.12 did this to the page's first load now and then: two
//! module scripts stalled until the navigation timed out). Here no
//! connection waits for another; an idle one is closed after
//! [`IDLE_TIMEOUT`].

use std::io::{ErrorKind, Read, Write};
use std::net::{Shutdown, TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::proc::Result;

/// A keep-alive connection with no request for this long is closed.
pub const IDLE_TIMEOUT: Duration = Duration::from_secs(15);
/// A request head must be whole this long after its first byte.
pub const HEAD_TIMEOUT: Duration = Duration::from_secs(10);
/// Connections served at once; a browser opens six, a page's tests a few
/// dozen at most.
pub const MAX_CONNECTIONS: usize = 128;
/// The longest request head read; a longer one is refused (431).
const MAX_HEAD: usize = 16 * 1024;
const MAX_HEADERS: usize = 64;

/// Serves `dir` on 127.0.0.1:`port` until interrupted.
pub fn serve_forever(root: &Path, dir: &Path, port: u16) -> Result<()> {
    let (url, handle) = spawn(root, dir, port)?;
    println!("Bowden Lab is served at {url}  (Ctrl-C stops it)");
    handle
        .join()
        .map_err(|_| "the server thread panicked".to_string())
}

/// Starts serving `dir` on 127.0.0.1:`port` (0 picks a free port) in a
/// thread, and returns its URL.
pub fn spawn(root: &Path, dir: &Path, port: u16) -> Result<(String, JoinHandle<()>)> {
    spawn_with(root, dir, port, Limits::DEFAULT)
}

/// How much the server takes.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Connections served at once.
    pub max_connections: usize,
    /// A request head's time from its first byte.
    pub head_timeout: Duration,
    /// A keep-alive connection's time without a request.
    pub idle_timeout: Duration,
}

impl Limits {
    /// The served site's.
    pub const DEFAULT: Limits = Limits {
        max_connections: MAX_CONNECTIONS,
        head_timeout: HEAD_TIMEOUT,
        idle_timeout: IDLE_TIMEOUT,
    };
}

/// [`spawn`] with other limits (the tests' short ones).
pub fn spawn_with(
    root: &Path,
    dir: &Path,
    port: u16,
    limits: Limits,
) -> Result<(String, JoinHandle<()>)> {
    let listener = TcpListener::bind(("127.0.0.1", port))
        .map_err(|e| format!("cannot listen on 127.0.0.1:{port}: {e}"))?;
    let addr = listener
        .local_addr()
        .map_err(|e| format!("the server has no address: {e}"))?;
    let site = Arc::new(Site {
        dir: dir.to_path_buf(),
        csp: content_security_policy(root)?,
        embed_csp: embed_content_security_policy(root)?,
        port: addr.port(),
        limits,
        open: AtomicUsize::new(0),
    });
    let url = format!("http://{addr}/");
    let handle = std::thread::spawn(move || {
        for stream in listener.incoming() {
            // A connection that failed before it was accepted is the
            // client's to retry; the pause keeps an error that repeats (no
            // file descriptors left) from spinning a core.
            let Ok(stream) = stream else {
                std::thread::sleep(Duration::from_millis(10));
                continue;
            };
            if site.open.fetch_add(1, Ordering::SeqCst) >= site.limits.max_connections {
                site.open.fetch_sub(1, Ordering::SeqCst);
                refuse_busy(stream);
                continue;
            }
            let site = Arc::clone(&site);
            let spawned = std::thread::Builder::new()
                .name("serve-connection".into())
                .spawn(move || {
                    site.connection(stream);
                    site.open.fetch_sub(1, Ordering::SeqCst);
                });
            if let Err(e) = spawned {
                eprintln!("serve: cannot start a thread for a connection: {e}");
            }
        }
    });
    Ok((url, handle))
}

/// Over the cap: 503 and the close, from the accepting thread, without
/// waiting on the client.
fn refuse_busy(mut stream: TcpStream) {
    stream
        .set_write_timeout(Some(Duration::from_millis(100)))
        .ok();
    let body = "service unavailable: too many connections\n";
    let reply = format!(
        "HTTP/1.1 503 Service Unavailable\r\nContent-Type: text/plain; charset=utf-8\r\n\
         Content-Length: {}\r\nRetry-After: 1\r\nConnection: close\r\n\r\n{body}",
        body.len()
    );
    stream.write_all(reply.as_bytes()).ok();
    stream.shutdown(Shutdown::Both).ok();
}

struct Site {
    dir: PathBuf,
    csp: String,
    /// The embed page's: the same but for who may frame it.
    embed_csp: String,
    /// The port it listens on, for the `Host` check.
    port: u16,
    limits: Limits,
    /// Connections open now.
    open: AtomicUsize,
}

/// What one request gets, and what follows it on the connection.
struct Answer {
    reply: Reply,
    /// HEAD: the head of the reply only.
    head_only: bool,
    /// The connection stays open for the next request.
    keep_alive: bool,
    /// How many bytes of the read buffer the request took.
    used: usize,
}

/// A response: status, content type and body.
struct Reply {
    status: u16,
    reason: &'static str,
    content_type: &'static str,
    body: Vec<u8>,
    /// Who may frame it, and what it may ask of the browser.
    framing: Framing,
}

/// The two policies a reply is sent with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Framing {
    /// Every reply but the embed page: framed by no one; Web Serial and
    /// WebUSB from this origin, for the hardware link.
    Own,
    /// The embed page: framed by [`EMBED_FRAME_ANCESTORS`]; neither Web
    /// Serial nor WebUSB, so a page that frames it cannot reach a device
    /// through it.
    Embed,
}

impl Reply {
    fn text(status: u16, reason: &'static str) -> Reply {
        Reply {
            status,
            reason,
            content_type: "text/plain; charset=utf-8",
            body: format!("{}\n", reason.to_lowercase()).into_bytes(),
            framing: Framing::Own,
        }
    }
}

impl Answer {
    /// An answer after which the connection is closed.
    fn closing(reply: Reply) -> Answer {
        Answer {
            reply,
            head_only: false,
            keep_alive: false,
            used: 0,
        }
    }
}

impl Site {
    /// Answers the requests of one connection until the client closes it,
    /// asks to, idles for [`IDLE_TIMEOUT`] or sends what is not HTTP.
    fn connection(&self, mut stream: TcpStream) {
        // Errors here are a client that went away: nothing to report.
        stream.set_read_timeout(Some(self.limits.idle_timeout)).ok();
        // A client that stops reading cannot hold the thread either.
        stream
            .set_write_timeout(Some(self.limits.idle_timeout))
            .ok();
        stream.set_nodelay(true).ok();
        let mut buf: Vec<u8> = Vec::with_capacity(4096);
        while let Some(answer) = self.next_request(&mut stream, &mut buf) {
            let (csp, permissions) = match answer.reply.framing {
                Framing::Own => (self.csp.as_str(), PERMISSIONS),
                Framing::Embed => (self.embed_csp.as_str(), EMBED_PERMISSIONS),
            };
            if write_reply(&mut stream, &answer, csp, permissions).is_err() {
                return;
            }
            if !answer.keep_alive {
                close_after_reply(stream);
                return;
            }
            buf.drain(..answer.used);
        }
    }

    /// Reads one request head into `buf` (more bytes as needed) and answers
    /// it. `None`: the connection is over (closed, idle, broken).
    fn next_request(&self, stream: &mut TcpStream, buf: &mut Vec<u8>) -> Option<Answer> {
        // The head's clock starts at its first byte (an idle connection
        // waits on the idle timeout instead); each read may take only what
        // is left of it, so one byte at a time cannot hold the thread.
        let mut head_deadline =
            (!buf.is_empty()).then(|| Instant::now() + self.limits.head_timeout);
        loop {
            let mut headers = [httparse::EMPTY_HEADER; MAX_HEADERS];
            let mut request = httparse::Request::new(&mut headers);
            match request.parse(buf) {
                Ok(httparse::Status::Complete(used)) => {
                    let method = request.method.unwrap_or("");
                    let path = request.path.unwrap_or("/");
                    let http_1_1 = request.version == Some(1);
                    let header = |name: &str| {
                        request
                            .headers
                            .iter()
                            .find(|h| h.name.eq_ignore_ascii_case(name))
                            .map(|h| String::from_utf8_lossy(h.value).to_ascii_lowercase())
                    };
                    let connection = header("connection").unwrap_or_default();
                    let host_ok = match header("host") {
                        Some(host) => self.is_our_host(&host),
                        // HTTP/1.0 may leave it out; 1.1 must send it.
                        None => !http_1_1,
                    };
                    let has_body = header("content-length").is_some_and(|v| v.trim() != "0")
                        || header("transfer-encoding").is_some();
                    // A body is never read, so a request with one ends the
                    // connection.
                    let keep_alive = http_1_1 && !connection.contains("close") && !has_body;
                    let reply = match method {
                        _ if !host_ok => Reply::text(421, "Misdirected Request"),
                        "GET" | "HEAD" => self.file(path),
                        _ => Reply::text(405, "Method Not Allowed"),
                    };
                    return Some(Answer {
                        reply,
                        head_only: method == "HEAD",
                        keep_alive,
                        used,
                    });
                }
                Ok(httparse::Status::Partial) if buf.len() >= MAX_HEAD => {
                    return Some(Answer::closing(Reply::text(
                        431,
                        "Request Header Fields Too Large",
                    )));
                }
                Ok(httparse::Status::Partial) => {}
                Err(httparse::Error::TooManyHeaders) => {
                    return Some(Answer::closing(Reply::text(
                        431,
                        "Request Header Fields Too Large",
                    )));
                }
                Err(_) => return Some(Answer::closing(Reply::text(400, "Bad Request"))),
            }
            if let Some(deadline) = head_deadline {
                let left = deadline.saturating_duration_since(Instant::now());
                if left.is_zero() {
                    return Some(Answer::closing(Reply::text(408, "Request Timeout")));
                }
                stream.set_read_timeout(Some(left)).ok();
            }
            let mut chunk = [0u8; 4096];
            match stream.read(&mut chunk) {
                Ok(0) => return None,
                Ok(n) => {
                    head_deadline.get_or_insert_with(|| Instant::now() + self.limits.head_timeout);
                    buf.extend_from_slice(&chunk[..n]);
                }
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e)
                    if head_deadline.is_some()
                        && matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) =>
                {
                    return Some(Answer::closing(Reply::text(408, "Request Timeout")));
                }
                Err(_) => return None,
            }
        }
    }

    /// True when `host` (lower-cased) names this server on the loopback:
    /// `127.0.0.1`, `localhost` or `[::1]`, with this port or none. Any
    /// other name is a page that was not loaded from here (DNS rebinding).
    fn is_our_host(&self, host: &str) -> bool {
        let (name, port) = match host.rsplit_once(':') {
            Some((name, port)) if !name.is_empty() && !port.contains(']') => (name, Some(port)),
            _ => (host, None),
        };
        let port_ok = port.is_none_or(|p| p.parse::<u16>() == Ok(self.port));
        port_ok && matches!(name, "127.0.0.1" | "localhost" | "[::1]")
    }

    fn file(&self, url: &str) -> Reply {
        let Some(path) = resolve(&self.dir, url) else {
            return Reply::text(404, "Not Found");
        };
        let Ok(body) = std::fs::read(&path) else {
            return Reply::text(404, "Not Found");
        };
        // The site's own embed page only, by its real path: the query and
        // the spelling of the request do not change which file it is.
        let embed = self
            .dir
            .join(EMBED_PAGE)
            .canonicalize()
            .is_ok_and(|p| p == path);
        Reply {
            status: 200,
            reason: "OK",
            content_type: mime_type(&path),
            body,
            framing: if embed { Framing::Embed } else { Framing::Own },
        }
    }
}

/// Closes a connection after its last reply without losing the reply: a
/// socket closed with input unread (a body, the rest of an oversized head)
/// is reset, and a reset can discard the reply before the client reads it.
/// So: no more writes, then what the client still sends is read and
/// dropped for a moment.
fn close_after_reply(mut stream: TcpStream) {
    if stream.shutdown(Shutdown::Write).is_err() {
        return;
    }
    stream
        .set_read_timeout(Some(Duration::from_millis(500)))
        .ok();
    let mut sink = [0u8; 4096];
    let mut left: usize = 64 * 1024;
    while left > 0 {
        match stream.read(&mut sink) {
            Ok(0) | Err(_) => return,
            Ok(n) => left = left.saturating_sub(n),
        }
    }
}

fn write_reply(
    stream: &mut TcpStream,
    answer: &Answer,
    csp: &str,
    permissions: &str,
) -> std::io::Result<()> {
    let reply = &answer.reply;
    let head = format!(
        "HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\n\
         Content-Security-Policy: {csp}\r\nX-Content-Type-Options: nosniff\r\n\
         Referrer-Policy: no-referrer\r\nPermissions-Policy: {permissions}\r\n\
         Cache-Control: no-cache\r\n{}Connection: {}\r\n\r\n",
        reply.status,
        reply.reason,
        reply.content_type,
        reply.body.len(),
        if reply.status == 405 {
            "Allow: GET, HEAD\r\n"
        } else {
            ""
        },
        if answer.keep_alive {
            "keep-alive"
        } else {
            "close"
        },
    );
    // One write: head and body leave in the same segments.
    let mut out = head.into_bytes();
    if !answer.head_only {
        out.extend_from_slice(&reply.body);
    }
    stream.write_all(&out)?;
    stream.flush()
}

/// What the page may ask of the browser: Web Serial and WebUSB from this
/// origin only, for the hardware link; nothing else.
const PERMISSIONS: &str = "serial=(self), usb=(self), camera=(), microphone=(), geolocation=()";

/// The embed page may ask for nothing: no Web Serial, no WebUSB, even where
/// the page that frames it would delegate them (`<iframe allow="serial">`).
const EMBED_PERMISSIONS: &str = "serial=(), usb=(), camera=(), microphone=(), geolocation=()";

/// The page other sites may frame, at the site's top: `embed.html#v=3&…`.
pub const EMBED_PAGE: &str = "embed.html";

/// Who may frame the embed page: itself, any https page, and any page of
/// this machine's loopback at any port. Those are the origins a browser
/// counts as potentially trustworthy, and where an embed is expected: a
/// course site or a slide host over https, a slide deck or a test's host
/// page served on this machine. Being framed gives a host page nothing to
/// misuse: the embed page acts on nothing outside its frame (its link back
/// opens a new tab), and it gets neither Web Serial nor WebUSB
/// ([`EMBED_PERMISSIONS`]). So `*` would be safe too; this is the least that
/// serves, and a plain-http page from the network, which anyone on its path
/// can rewrite, is not among them.
pub const EMBED_FRAME_ANCESTORS: &str =
    "frame-ancestors 'self' https: http://127.0.0.1:* http://localhost:*";

/// The file under `dir` for a request path, or `None` for anything that
/// would leave `dir`, a symlink that points out of it included (both are
/// resolved to their real paths first).
fn resolve(dir: &Path, url: &str) -> Option<PathBuf> {
    let path = url.split(['?', '#']).next().unwrap_or("/");
    let path = if path.ends_with('/') {
        format!("{path}index.html")
    } else {
        path.to_string()
    };
    let relative = Path::new(path.trim_start_matches('/'));
    if !relative
        .components()
        .all(|c| matches!(c, Component::Normal(_)))
    {
        return None;
    }
    let real_dir = dir.canonicalize().ok()?;
    let real = dir.join(relative).canonicalize().ok()?;
    (real.starts_with(&real_dir) && real.is_file()).then_some(real)
}

fn mime_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "wasm" => "application/wasm",
        "json" => "application/json",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "ico" => "image/x-icon",
        "txt" | "" => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

/// The CSP of the page, read from the `<meta http-equiv>` in `index.html`
/// (one source, so a plain static host enforces the same policy), plus the
/// directive a meta tag cannot carry.
pub fn content_security_policy(root: &Path) -> Result<String> {
    Ok(format!(
        "{}; frame-ancestors 'none'",
        meta_policy(root, "index.html")?
    ))
}

/// The embed page's CSP: the page's, word for word, but for who may frame
/// it. `embed.html` carries the same meta tag (a test keeps the two equal).
pub fn embed_content_security_policy(root: &Path) -> Result<String> {
    Ok(format!(
        "{}; {EMBED_FRAME_ANCESTORS}",
        meta_policy(root, "index.html")?
    ))
}

/// The content of the Content-Security-Policy meta tag of `root/page`.
fn meta_policy(root: &Path, page: &str) -> Result<String> {
    let html =
        std::fs::read_to_string(root.join(page)).map_err(|e| format!("cannot read {page}: {e}"))?;
    let start = html
        .find("http-equiv=\"Content-Security-Policy\"")
        .ok_or_else(|| format!("{page} has no Content-Security-Policy meta tag"))?;
    let rest = &html[start..];
    let content = rest
        .find("content=\"")
        .map(|i| &rest[i + "content=\"".len()..])
        .and_then(|c| c.find('"').map(|j| &c[..j]))
        .ok_or_else(|| format!("the Content-Security-Policy meta tag of {page} has no content"))?;
    Ok(content.trim().trim_end_matches(';').to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_that_leave_the_site_are_refused() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        assert_eq!(resolve(dir, "/../Cargo.toml"), None);
        assert_eq!(resolve(dir, "/src/../../Cargo.toml"), None);
        assert_eq!(
            resolve(dir, "/Cargo.toml?x=1"),
            Some(dir.join("Cargo.toml"))
        );
    }

    #[test]
    fn wasm_is_served_as_application_wasm() {
        assert_eq!(
            mime_type(Path::new("pkg/bowden_wasm_bg.wasm")),
            "application/wasm"
        );
        assert_eq!(
            mime_type(Path::new("web/main.js")),
            "text/javascript; charset=utf-8"
        );
    }

    #[test]
    fn csp_header_comes_from_the_page_and_forbids_inline_script_and_eval() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .unwrap_or(Path::new("."));
        let csp = content_security_policy(root).unwrap_or_default();
        let script_src = csp
            .split(';')
            .map(str::trim)
            .find(|d| d.starts_with("script-src"))
            .unwrap_or_default();
        assert!(script_src.contains("'self'"), "{csp}");
        assert!(!script_src.contains("'unsafe-inline'"), "{csp}");
        assert!(!script_src.contains("'unsafe-eval'"), "{csp}");
        assert!(csp.contains("default-src 'self'"), "{csp}");
        assert!(csp.ends_with("frame-ancestors 'none'"), "{csp}");
    }

    /// A policy's directives by name, without `frame-ancestors`, and its
    /// `frame-ancestors`.
    fn directives(csp: &str) -> (Vec<&str>, Option<&str>) {
        let all: Vec<&str> = csp.split(';').map(str::trim).collect();
        let framing = all
            .iter()
            .copied()
            .find(|d| d.starts_with("frame-ancestors"));
        let rest = all
            .into_iter()
            .filter(|d| !d.starts_with("frame-ancestors"))
            .collect();
        (rest, framing)
    }

    #[test]
    fn the_embed_page_has_the_pages_csp_but_for_who_may_frame_it() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .unwrap_or(Path::new("."));
        // A static host enforces the meta tags: the two pages carry one policy.
        assert_eq!(
            meta_policy(root, "embed.html"),
            meta_policy(root, "index.html")
        );
        let page = content_security_policy(root).unwrap_or_default();
        let embed = embed_content_security_policy(root).unwrap_or_default();
        let (page_rest, page_framing) = directives(&page);
        let (embed_rest, embed_framing) = directives(&embed);
        assert!(!page_rest.is_empty());
        assert_eq!(embed_rest, page_rest);
        assert_eq!(page_framing, Some("frame-ancestors 'none'"));
        assert_eq!(embed_framing, Some(EMBED_FRAME_ANCESTORS));
        // No wildcard host and no plain-http origin beyond this machine.
        for source in EMBED_FRAME_ANCESTORS.split_whitespace().skip(1) {
            assert!(
                matches!(source, "'self'" | "https:")
                    || source.starts_with("http://127.0.0.1:")
                    || source.starts_with("http://localhost:"),
                "{source}"
            );
        }
    }

    /// A fresh site: `dir` under the system's temporary folder, with one
    /// script, served with the repository's CSP.
    fn serve_scratch(name: &str) -> (std::net::SocketAddr, PathBuf) {
        serve_scratch_with(name, Limits::DEFAULT)
    }

    fn serve_scratch_with(name: &str, limits: Limits) -> (std::net::SocketAddr, PathBuf) {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .unwrap_or(Path::new("."))
            .to_path_buf();
        let dir = std::env::temp_dir().join(format!("bowden-serve-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap_or_default();
        std::fs::write(dir.join("a.js"), "export const a = 1;\n").unwrap_or_default();
        let (url, _thread) = spawn_with(&root, &dir, 0, limits).unwrap_or_else(|e| panic!("{e}"));
        let addr = url
            .trim_start_matches("http://")
            .trim_end_matches('/')
            .parse()
            .unwrap_or_else(|e| panic!("{url}: {e}"));
        (addr, dir)
    }

    fn connect(addr: std::net::SocketAddr) -> TcpStream {
        let s = TcpStream::connect(addr).unwrap_or_else(|e| panic!("connect: {e}"));
        s.set_read_timeout(Some(Duration::from_secs(5)))
            .unwrap_or_default();
        s
    }

    /// Reads one response: status, headers (names lower-cased), body. A
    /// response that does not come within the stream's timeout fails.
    fn response(s: &mut TcpStream, head_only: bool) -> (u16, Vec<(String, String)>, Vec<u8>) {
        let mut buf = Vec::new();
        loop {
            let mut headers = [httparse::EMPTY_HEADER; 32];
            let mut r = httparse::Response::new(&mut headers);
            if let Ok(httparse::Status::Complete(n)) = r.parse(&buf) {
                let headers: Vec<(String, String)> = r
                    .headers
                    .iter()
                    .map(|h| {
                        (
                            h.name.to_ascii_lowercase(),
                            String::from_utf8_lossy(h.value).into_owned(),
                        )
                    })
                    .collect();
                let len: usize = headers
                    .iter()
                    .find(|(k, _)| k == "content-length")
                    .and_then(|(_, v)| v.parse().ok())
                    .unwrap_or(0);
                let want = if head_only { 0 } else { len };
                let status = r.code.unwrap_or(0);
                while buf.len() < n + want {
                    let mut chunk = [0u8; 4096];
                    let k = s.read(&mut chunk).unwrap_or_else(|e| panic!("body: {e}"));
                    assert!(k > 0, "the connection closed inside a body");
                    buf.extend_from_slice(&chunk[..k]);
                }
                return (status, headers, buf[n..n + want].to_vec());
            }
            let mut chunk = [0u8; 4096];
            let k = s
                .read(&mut chunk)
                .unwrap_or_else(|e| panic!("no response: {e}"));
            assert!(k > 0, "the connection closed before a response");
            buf.extend_from_slice(&chunk[..k]);
        }
    }

    fn get(s: &mut TcpStream, path: &str) -> (u16, Vec<(String, String)>, Vec<u8>) {
        write!(
            s,
            "GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: keep-alive\r\n\r\n"
        )
        .unwrap_or_default();
        response(s, false)
    }

    fn header<'a>(headers: &'a [(String, String)], name: &str) -> &'a str {
        headers
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
            .unwrap_or("")
    }

    #[test]
    fn a_burst_of_connections_is_all_answered_while_earlier_ones_idle() {
        let (addr, dir) = serve_scratch("burst");
        // A browser keeps its connections open between requests...
        let mut idle: Vec<TcpStream> = (0..6).map(|_| connect(addr)).collect();
        for s in &mut idle {
            assert_eq!(get(s, "/a.js").0, 200);
        }
        // ...and opens more at once for a page's modules.
        let mut burst: Vec<TcpStream> = (0..12).map(|_| connect(addr)).collect();
        for s in &mut burst {
            write!(s, "GET /a.js HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").unwrap_or_default();
        }
        for s in &mut burst {
            let (status, headers, body) = response(s, false);
            assert_eq!(status, 200);
            assert_eq!(
                header(&headers, "content-type"),
                "text/javascript; charset=utf-8"
            );
            assert_eq!(body, b"export const a = 1;\n");
        }
        // The idle ones still serve their next request.
        for s in &mut idle {
            assert_eq!(get(s, "/a.js").0, 200);
        }
        std::fs::remove_dir_all(dir).unwrap_or_default();
    }

    #[test]
    fn head_gets_the_headers_of_get_and_no_body() {
        let (addr, dir) = serve_scratch("head");
        let mut s = connect(addr);
        let (_, get_headers, body) = get(&mut s, "/a.js?v=2");
        write!(s, "HEAD /a.js HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").unwrap_or_default();
        let (status, headers, _) = response(&mut s, true);
        assert_eq!(status, 200);
        assert_eq!(header(&headers, "content-length"), body.len().to_string());
        assert_eq!(
            header(&headers, "content-security-policy"),
            header(&get_headers, "content-security-policy")
        );
        assert!(header(&headers, "content-security-policy").contains("default-src 'self'"));
        // Nothing of a body followed: the next request's answer is next.
        assert_eq!(get(&mut s, "/a.js").2, body);
        std::fs::remove_dir_all(dir).unwrap_or_default();
    }

    #[test]
    fn missing_files_get_404_other_methods_405_oversized_heads_431_and_garbage_400() {
        let (addr, dir) = serve_scratch("errors");
        let mut s = connect(addr);
        let (status, headers, _) = get(&mut s, "/nope.js");
        assert_eq!(
            (status, header(&headers, "connection")),
            (404, "keep-alive")
        );
        assert_eq!(get(&mut s, "/../Cargo.toml").0, 404);
        write!(s, "DELETE /a.js HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").unwrap_or_default();
        let (status, headers, _) = response(&mut s, false);
        assert_eq!((status, header(&headers, "allow")), (405, "GET, HEAD"));

        let mut many = connect(addr);
        let lines: String = (0..100).map(|i| format!("X-{i}: y\r\n")).collect();
        write!(many, "GET /a.js HTTP/1.1\r\nHost: 127.0.0.1\r\n{lines}\r\n").unwrap_or_default();
        assert_eq!(response(&mut many, false).0, 431);

        // A body is not read: the reply still arrives whole, then the close.
        let mut post = connect(addr);
        let body = "z".repeat(200_000);
        write!(
            post,
            "POST /a.js HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: {}\r\n\r\n",
            body.len()
        )
        .unwrap_or_default();
        post.write_all(body.as_bytes()).unwrap_or_default();
        let (status, headers, _) = response(&mut post, false);
        assert_eq!((status, header(&headers, "connection")), (405, "close"));

        let mut g = connect(addr);
        g.write_all(b"\x00\xff\x13 nonsense\r\n\r\n")
            .unwrap_or_default();
        let (status, headers, _) = response(&mut g, false);
        assert_eq!((status, header(&headers, "connection")), (400, "close"));
        let mut rest = [0u8; 16];
        assert_eq!(
            g.read(&mut rest).unwrap_or(99),
            0,
            "a bad request ends the connection"
        );
        std::fs::remove_dir_all(dir).unwrap_or_default();
    }

    #[test]
    fn a_client_that_asks_to_close_is_answered_then_closed() {
        let (addr, dir) = serve_scratch("close");
        let mut s = connect(addr);
        write!(
            s,
            "GET /a.js HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"
        )
        .unwrap_or_default();
        let (status, headers, _) = response(&mut s, false);
        assert_eq!((status, header(&headers, "connection")), (200, "close"));
        let mut rest = [0u8; 16];
        assert_eq!(s.read(&mut rest).unwrap_or(99), 0);
        std::fs::remove_dir_all(dir).unwrap_or_default();
    }

    #[test]
    fn a_slow_header_is_cut_at_the_head_timeout_with_408() {
        let limits = Limits {
            head_timeout: Duration::from_millis(400),
            ..Limits::DEFAULT
        };
        let (addr, dir) = serve_scratch_with("slow", limits);
        let mut s = connect(addr);
        let start = Instant::now();
        // A byte every 100 ms: each read would reset a plain read timeout.
        let head = b"GET /a.js HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ";
        let mut refused = false;
        for b in head.iter().chain(b"aaaaaaaaaaaaaaaaaaaaaaaaaaaaaa".iter()) {
            if s.write_all(&[*b]).is_err() {
                refused = true;
                break;
            }
            std::thread::sleep(Duration::from_millis(100));
            if start.elapsed() > Duration::from_millis(800) {
                break;
            }
        }
        let (status, headers, _) = response(&mut s, false);
        assert_eq!(
            (status, header(&headers, "connection")),
            (408, "close"),
            "{refused}"
        );
        let elapsed = start.elapsed();
        assert!(elapsed < Duration::from_millis(1500), "{elapsed:?}");
        std::fs::remove_dir_all(dir).unwrap_or_default();
    }

    #[test]
    fn connections_over_the_cap_get_503_at_once_and_a_freed_slot_serves_again() {
        let limits = Limits {
            max_connections: 3,
            ..Limits::DEFAULT
        };
        let (addr, dir) = serve_scratch_with("cap", limits);
        let mut held: Vec<TcpStream> = (0..3).map(|_| connect(addr)).collect();
        for s in &mut held {
            assert_eq!(get(s, "/a.js").0, 200);
        }
        let mut extra = connect(addr);
        let start = Instant::now();
        write!(extra, "GET /a.js HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").unwrap_or_default();
        let (status, headers, _) = response(&mut extra, false);
        assert_eq!((status, header(&headers, "retry-after")), (503, "1"));
        assert!(start.elapsed() < Duration::from_secs(1));
        // One closes: its slot serves the next.
        drop(held.pop());
        let deadline = Instant::now() + Duration::from_secs(5);
        loop {
            let mut next = connect(addr);
            write!(next, "GET /a.js HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n").unwrap_or_default();
            let status = response(&mut next, false).0;
            if status == 200 {
                break;
            }
            assert!(
                Instant::now() < deadline,
                "the freed slot never served: {status}"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
        std::fs::remove_dir_all(dir).unwrap_or_default();
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_out_of_the_site_is_not_followed() {
        let (addr, dir) = serve_scratch("symlink");
        let outside =
            std::env::temp_dir().join(format!("bowden-serve-secret-{}", std::process::id()));
        std::fs::write(&outside, "secret\n").unwrap_or_default();
        std::os::unix::fs::symlink(&outside, dir.join("planted.txt")).unwrap_or_default();
        std::os::unix::fs::symlink(dir.join("a.js"), dir.join("inside.js")).unwrap_or_default();
        std::os::unix::fs::symlink(std::env::temp_dir(), dir.join("tmp")).unwrap_or_default();
        let mut s = connect(addr);
        assert_eq!(get(&mut s, "/planted.txt").0, 404);
        assert_eq!(
            get(
                &mut s,
                &format!(
                    "/tmp/{}",
                    outside.file_name().unwrap_or_default().to_string_lossy()
                )
            )
            .0,
            404
        );
        assert_eq!(
            get(&mut s, "/inside.js").0,
            200,
            "a link within the site is fine"
        );
        std::fs::remove_file(outside).unwrap_or_default();
        std::fs::remove_dir_all(dir).unwrap_or_default();
    }

    #[test]
    fn only_this_machines_loopback_names_are_served() {
        let (addr, dir) = serve_scratch("host");
        let port = addr.port();
        for (host, status) in [
            (format!("127.0.0.1:{port}"), 200),
            (format!("localhost:{port}"), 200),
            (format!("[::1]:{port}"), 200),
            ("localhost".to_string(), 200),
            (format!("evil.example:{port}"), 421),
            ("evil.example".to_string(), 421),
            (format!("127.0.0.1:{}", port.wrapping_add(1)), 421),
            (format!("127.0.0.1.evil.example:{port}"), 421),
        ] {
            let mut s = connect(addr);
            write!(s, "GET /a.js HTTP/1.1\r\nHost: {host}\r\n\r\n").unwrap_or_default();
            assert_eq!(response(&mut s, false).0, status, "{host}");
        }
        // HTTP/1.1 without a Host is refused too; 1.0 may leave it out.
        let mut s = connect(addr);
        write!(s, "GET /a.js HTTP/1.1\r\n\r\n").unwrap_or_default();
        assert_eq!(response(&mut s, false).0, 421);
        let mut s = connect(addr);
        write!(s, "GET /a.js HTTP/1.0\r\n\r\n").unwrap_or_default();
        assert_eq!(response(&mut s, false).0, 200);
        std::fs::remove_dir_all(dir).unwrap_or_default();
    }

    #[test]
    fn only_the_embed_page_may_be_framed_by_other_sites_and_it_gets_no_serial_or_usb() {
        let (addr, dir) = serve_scratch("embed");
        for (file, text) in [
            ("index.html", "<!doctype html><title>page</title>\n"),
            ("embed.html", "<!doctype html><title>embed</title>\n"),
            (
                "web/embed.html",
                "<!doctype html><title>not the embed</title>\n",
            ),
        ] {
            let path = dir.join(file);
            std::fs::create_dir_all(path.parent().unwrap_or(&dir)).unwrap_or_default();
            std::fs::write(path, text).unwrap_or_default();
        }
        let mut s = connect(addr);
        let mut policies = |path: &str| {
            let (status, headers, _) = get(&mut s, path);
            (
                status,
                header(&headers, "content-security-policy").to_string(),
                header(&headers, "permissions-policy").to_string(),
            )
        };
        let (status, page_csp, page_permissions) = policies("/");
        assert_eq!(status, 200);
        let (page_rest, page_framing) = directives(&page_csp);
        assert_eq!(page_framing, Some("frame-ancestors 'none'"));
        // The embed page, however it is asked for.
        for path in [
            "/embed.html",
            "/embed.html?plot=velocity",
            "//embed.html",
            "/embed.html#v=2&phi_deg=90",
        ] {
            let (status, csp, permissions) = policies(path);
            assert_eq!(status, 200, "{path}");
            let (rest, framing) = directives(&csp);
            assert_eq!(framing, Some(EMBED_FRAME_ANCESTORS), "{path}: {csp}");
            assert_eq!(rest, page_rest, "{path}: the rest of the CSP is the page's");
            let entries: Vec<&str> = permissions.split(", ").collect();
            assert!(entries.contains(&"serial=()"), "{path}: {permissions}");
            assert!(entries.contains(&"usb=()"), "{path}: {permissions}");
            assert!(!permissions.contains("(self)"), "{path}: {permissions}");
            // Everything else it is denied, the page is denied too.
            for entry in page_permissions.split(", ") {
                if !entry.starts_with("serial=") && !entry.starts_with("usb=") {
                    assert!(entries.contains(&entry), "{path}: {entry} in {permissions}");
                }
            }
        }
        // Every other reply: framed by no one; serial and USB for this origin.
        for (path, want) in [
            ("/index.html", 200),
            ("/a.js", 200),
            ("/web/embed.html", 200),
            ("/embed.htm", 404),
        ] {
            let (status, csp, permissions) = policies(path);
            assert_eq!(status, want, "{path}");
            assert_eq!(csp, page_csp, "{path}");
            assert_eq!(permissions, page_permissions, "{path}");
            assert!(
                permissions.contains("serial=(self)") && permissions.contains("usb=(self)"),
                "{path}: {permissions}"
            );
        }
        std::fs::remove_dir_all(dir).unwrap_or_default();
    }

    #[test]
    fn every_reply_says_no_referrer_and_what_the_page_may_use() {
        let (addr, dir) = serve_scratch("headers");
        let mut s = connect(addr);
        let (_, headers, _) = get(&mut s, "/a.js");
        assert_eq!(header(&headers, "referrer-policy"), "no-referrer");
        let permissions = header(&headers, "permissions-policy");
        assert!(
            permissions.contains("serial=(self)") && permissions.contains("usb=(self)"),
            "{permissions}"
        );
        std::fs::remove_dir_all(dir).unwrap_or_default();
    }
}
