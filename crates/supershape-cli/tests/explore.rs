//! `supershape explore`: the binary serves the page and the API on the port it prints, and a
//! port that cannot be bound is a one-line error.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};

struct Server(Child);

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Starts `supershape explore` on a free port; returns it and its address (host:port).
fn start() -> (Server, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_supershape"))
        .args(["explore", "--port", "0", "--json"])
        .stdout(Stdio::piped())
        .spawn()
        .expect("binary runs");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
    let url: serde_json::Value = serde_json::from_str(&line).unwrap_or_else(|e| panic!("{e}: {line:?}"));
    let address = url["url"].as_str().unwrap().trim_start_matches("http://").trim_end_matches('/').to_string();
    (Server(child), address)
}

/// One HTTP/1.1 exchange; returns the whole response as text.
fn exchange(address: &str, request: &str) -> String {
    let mut stream = TcpStream::connect(address).unwrap();
    stream.write_all(request.as_bytes()).unwrap();
    let mut response = Vec::new();
    stream.read_to_end(&mut response).unwrap();
    String::from_utf8_lossy(&response).into_owned()
}

#[test]
fn serves_the_page_and_the_api_on_loopback() {
    let (_server, address) = start();
    assert!(address.starts_with("127.0.0.1:"), "{address}");
    let page = exchange(&address, "GET / HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
    assert!(page.starts_with("HTTP/1.1 200"), "{page:.200}");
    assert!(page.contains("Shape Explorer"));
    let body = r#"{"shape":{"kind":"superellipsoid","eps1":0.5}}"#;
    let request = format!(
        "POST /api/encode HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    );
    let encoded = exchange(&address, &request);
    assert!(encoded.starts_with("HTTP/1.1 200") && encoded.contains(r#""code":"sq-"#), "{encoded}");
    let missing = exchange(&address, "GET /../Cargo.toml HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
    assert!(missing.starts_with("HTTP/1.1 404"), "{missing:.200}");
    let rebound = exchange(&address, "GET / HTTP/1.1\r\nHost: rebound.example\r\nConnection: close\r\n\r\n");
    assert!(rebound.starts_with("HTTP/1.1 403"), "{rebound:.200}");
}

#[test]
fn a_busy_port_is_a_one_line_error() {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let out = Command::new(env!("CARGO_BIN_EXE_supershape")).args(["explore", "--port", &port]).output().unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(stderr.contains(&port), "{stderr}");
}
