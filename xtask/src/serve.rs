//! A small static file server for the site: correct MIME types (wasm as
//! `application/wasm`) and the page's Content-Security-Policy as a header.

use std::path::{Component, Path, PathBuf};
use std::thread::JoinHandle;

use tiny_http::{Header, Response, Server};

use crate::proc::Result;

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
    let csp = content_security_policy(root)?;
    let server = Server::http(("127.0.0.1", port))
        .map_err(|e| format!("cannot listen on 127.0.0.1:{port}: {e}"))?;
    let addr = server
        .server_addr()
        .to_ip()
        .ok_or("the server has no IP address")?;
    let url = format!("http://{addr}/");
    let server = std::sync::Arc::new(server);
    // Several handlers, so that one slow client (a stalled socket, a
    // browser's speculative connection) cannot hold up the page's other
    // requests.
    let handlers: Vec<JoinHandle<()>> = (0..4)
        .map(|_| {
            let server = std::sync::Arc::clone(&server);
            let dir = dir.to_path_buf();
            let csp = csp.clone();
            std::thread::spawn(move || {
                for request in server.incoming_requests() {
                    let response = respond(&dir, request.url(), &csp);
                    // A client that went away is not our problem.
                    request.respond(response).ok();
                }
            })
        })
        .collect();
    let handle = std::thread::spawn(move || {
        for h in handlers {
            h.join().ok();
        }
    });
    Ok((url, handle))
}

fn respond(dir: &Path, url: &str, csp: &str) -> Response<std::io::Cursor<Vec<u8>>> {
    let Some(path) = resolve(dir, url) else {
        return Response::from_string("not found\n").with_status_code(404);
    };
    let Ok(body) = std::fs::read(&path) else {
        return Response::from_string("not found\n").with_status_code(404);
    };
    let mut response = Response::from_data(body);
    for (name, value) in [
        ("Content-Type", mime_type(&path)),
        ("Content-Security-Policy", csp),
        ("X-Content-Type-Options", "nosniff"),
        ("Cache-Control", "no-cache"),
    ] {
        if let Ok(h) = Header::from_bytes(name.as_bytes(), value.as_bytes()) {
            response.add_header(h);
        }
    }
    response
}

/// The file under `dir` for a request path, or `None` for anything that
/// would leave `dir`.
fn resolve(dir: &Path, url: &str) -> Option<PathBuf> {
    let path = url.split(['?', '#']).next().unwrap_or("/");
    let path = if path.ends_with('/') {
        format!("{path}index.html")
    } else {
        path.to_string()
    };
    let relative = Path::new(path.trim_start_matches('/'));
    relative
        .components()
        .all(|c| matches!(c, Component::Normal(_)))
        .then(|| dir.join(relative))
        .filter(|p| p.is_file())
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
    let html = std::fs::read_to_string(root.join("index.html"))
        .map_err(|e| format!("cannot read index.html: {e}"))?;
    let start = html
        .find("http-equiv=\"Content-Security-Policy\"")
        .ok_or("index.html has no Content-Security-Policy meta tag")?;
    let rest = &html[start..];
    let content = rest
        .find("content=\"")
        .map(|i| &rest[i + "content=\"".len()..])
        .and_then(|c| c.find('"').map(|j| &c[..j]))
        .ok_or("the Content-Security-Policy meta tag has no content")?;
    Ok(format!(
        "{}; frame-ancestors 'none'",
        content.trim().trim_end_matches(';')
    ))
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
}
