//! `thrust serve`: the server started on a free loopback port, every endpoint held against
//! the command line's JSON, the refusals (400, 413, 503), 50 requests at once, a storm of
//! 1,000, and the page in headless Chromium.

use crate::util::{Sandbox, binary, number, repo};
use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};

/// A running `thrust serve`, stopped when dropped.
struct Server {
    child: Child,
    address: String,
    _sandbox: Sandbox,
}

impl Server {
    fn start(extra: &[&str]) -> Server {
        let sandbox = Sandbox::new();
        let mut child = Command::new(binary())
            .args(["serve", "--port", "0"])
            .args(extra)
            .current_dir(sandbox.dir.path())
            .env("THRUST_LIBRARY", sandbox.library())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .unwrap();
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let address = line
            .trim()
            .strip_prefix("thrust serve: http://")
            .and_then(|rest| rest.strip_suffix('/'))
            .unwrap_or_else(|| panic!("no URL in {line:?}"))
            .to_string();
        assert!(address.starts_with("127.0.0.1:"), "{address}");
        Server {
            child,
            address,
            _sandbox: sandbox,
        }
    }

    /// One HTTP/1.1 request; the status and the body.
    fn request(&self, method: &str, path: &str, content_type: &str, body: &[u8]) -> (u16, String) {
        let mut stream = TcpStream::connect(&self.address).unwrap();
        let head = format!(
            "{method} {path} HTTP/1.1\r\nHost: {}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
            self.address,
            body.len()
        );
        stream.write_all(head.as_bytes()).unwrap();
        // A server may answer (413) before it has read all of a large body.
        let _ = stream.write_all(body);
        let mut answer = Vec::new();
        let _ = stream.read_to_end(&mut answer);
        let answer = String::from_utf8_lossy(&answer).into_owned();
        let (head, body) = answer.split_once("\r\n\r\n").unwrap_or((&answer, ""));
        let status = head
            .split_whitespace()
            .nth(1)
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("no status in {head:?}"));
        let body = if head
            .to_ascii_lowercase()
            .contains("transfer-encoding: chunked")
        {
            unchunk(body)
        } else {
            body.to_string()
        };
        (status, body)
    }

    fn get(&self, path: &str) -> (u16, String) {
        self.request("GET", path, "text/plain", b"")
    }

    fn json(&self, method: &str, path: &str, content_type: &str, body: &[u8]) -> Value {
        let (status, text) = self.request(method, path, content_type, body);
        assert_eq!(status, 200, "{path}: {text}");
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}: {text}"))
    }

    fn resident_kib(&self) -> u64 {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.child.id())).unwrap();
        status
            .lines()
            .find_map(|l| l.strip_prefix("VmRSS:"))
            .and_then(|v| v.split_whitespace().next()?.parse().ok())
            .unwrap()
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn unchunk(body: &str) -> String {
    let mut out = String::new();
    let mut rest = body;
    while let Some((size, after)) = rest.split_once("\r\n") {
        let size = usize::from_str_radix(size.trim(), 16).unwrap_or(0);
        if size == 0 {
            break;
        }
        out.push_str(&after[..size]);
        rest = &after[size + 2..];
    }
    out
}

/// What the command line prints for `args`, run from the repository's root (so that files
/// are named as the server names them).
fn cli_json(args: &[&str]) -> Value {
    let sandbox = Sandbox::new();
    let output = Command::new(binary())
        .args(args)
        .current_dir(repo("."))
        .env("THRUST_LIBRARY", sandbox.library())
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).unwrap()
}

fn text_of(example: &str) -> String {
    std::fs::read_to_string(repo(&format!("examples/{example}.toml"))).unwrap()
}

#[test]
fn sim_and_aero_answer_what_the_command_line_prints() {
    let server = Server::start(&[]);
    // The rocket file's text as the body.
    let alpha = text_of("alpha_c6");
    let answered = server.json("POST", "/api/sim", "text/plain", alpha.as_bytes());
    assert_eq!(
        answered,
        cli_json(&["sim", "examples/alpha_c6.toml", "--format", "json"])
    );
    // JSON naming the example it came from: its motor file and data files are the embedded
    // ones beside it (a team's static-fire CSV curve among them, clamped as asked).
    for example in [
        "flights/bella-lui-2020/bella-lui",
        "static_fire/h128_static_fire",
    ] {
        let body = json!({"rocket": text_of(example), "example": example}).to_string();
        let answered = server.json("POST", "/api/sim", "application/json", body.as_bytes());
        let expected = cli_json(&[
            "sim",
            &format!("examples/{example}.toml"),
            "--format",
            "json",
        ]);
        assert_eq!(answered, expected, "{example}");
    }
    // Another motor, as --motor.
    let body = json!({"rocket": alpha, "motor": "B6-4"}).to_string();
    let answered = server.json("POST", "/api/sim", "application/json", body.as_bytes());
    let expected = cli_json(&[
        "sim",
        "examples/alpha_c6.toml",
        "--motor",
        "B6-4",
        "--format",
        "json",
    ]);
    assert_eq!(answered, expected);
    // With the samples: the report and the CSV's columns.
    let answered = server.json(
        "POST",
        "/api/sim?samples=true",
        "application/toml",
        alpha.as_bytes(),
    );
    assert_eq!(
        number(&answered["report"], "apogee_m"),
        number(&expected_alpha(), "apogee_m")
    );
    let samples = answered["samples"].as_object().unwrap();
    let altitudes = samples["altitude_m"].as_array().unwrap();
    assert!(altitudes.len() > 1000 && samples.contains_key("crossrange_m"));
    let highest = altitudes
        .iter()
        .filter_map(Value::as_f64)
        .fold(0.0, f64::max);
    assert!((highest - number(&answered["report"], "apogee_m")).abs() < 1e-6);
    // And the flight's panels as `thrust sim --plot` draws them.
    let answered = server.json(
        "POST",
        "/api/sim?samples=true&plot=true",
        "text/plain",
        alpha.as_bytes(),
    );
    let plot = answered["plot"].as_str().unwrap();
    assert!(plot.starts_with("<svg") && plot.contains("altitude (m)"));
    // The airframe's figures.
    let parts = text_of("alpha_parts_c6");
    let answered = server.json("POST", "/api/aero", "text/plain", parts.as_bytes());
    assert_eq!(
        answered,
        cli_json(&["aero", "examples/alpha_parts_c6.toml", "--format", "json"])
    );
}

fn expected_alpha() -> Value {
    cli_json(&["sim", "examples/alpha_c6.toml", "--format", "json"])
}

#[test]
fn motors_examples_and_the_form_answer() {
    let server = Server::start(&[]);
    let found = server.json("GET", "/api/motors?q=c6", "text/plain", b"");
    let c6 = found
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["designation"] == "C6")
        .unwrap_or_else(|| panic!("no C6 in {found}"));
    assert!(c6.get("points").is_none());
    // The name lookup finds what a substring does not ("Estes C6-5" holds a delay).
    let named = server.json("GET", "/api/motors?q=Estes%20C6-5", "text/plain", b"");
    assert!(
        named
            .as_array()
            .unwrap()
            .iter()
            .any(|m| m["designation"] == "C6")
    );
    let id = c6["id"].as_u64().unwrap();
    let one = server.json("GET", &format!("/api/motors/{id}"), "text/plain", b"");
    let info = cli_json(&["info", "bundled:Estes_C6_1.eng", "--format", "json"]);
    assert_eq!(one["points"], info[0]["points"]);
    assert_eq!(one["total_impulse_ns"], info[0]["total_impulse_ns"]);
    assert_eq!(server.get("/api/motors/99999").0, 404);
    // Class and diameter filter as `thrust motors` does.
    let filtered = server.json(
        "GET",
        "/api/motors?class=C..D&diameter_mm=18",
        "text/plain",
        b"",
    );
    let listed = cli_json(&[
        "motors",
        "--class",
        "C..D",
        "--diameter",
        "18",
        "--format",
        "json",
    ]);
    let names = |list: &Value| -> std::collections::BTreeSet<String> {
        (list.as_array().unwrap().iter())
            .map(|m| format!("{} {}", m["manufacturer"], m["designation"]))
            .collect()
    };
    assert_eq!(names(&filtered), names(&listed));
    assert!(names(&filtered).len() >= 3, "{filtered}");
    assert_eq!(server.get("/api/motors?class=C..%3F").0, 400);
    // Every example, and each one's text as the file holds it.
    let examples = server.json("GET", "/api/examples", "text/plain", b"");
    let names: Vec<&str> = examples
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|e| e["name"].as_str())
        .collect();
    for wanted in [
        "alpha_c6",
        "suborbital-crew",
        "flights/ndrt-2020/ndrt",
        "calisto/calisto",
    ] {
        assert!(names.contains(&wanted), "{wanted}: {names:?}");
    }
    let one = server.json("GET", "/api/examples/suborbital-crew", "text/plain", b"");
    assert_eq!(one["rocket"], text_of("suborbital-crew"));
    // The form's fields of a rocket file, and the file with one changed.
    let alpha = text_of("alpha_c6");
    let fields = server.json("POST", "/api/rocket/fields", "text/plain", alpha.as_bytes());
    assert_eq!(fields["fields"]["rocket.cd"], 0.75);
    assert_eq!(fields["fields"]["motor.name"], "C6-5");
    assert_eq!(fields["fields"]["recovery.0.diameter_m"], 0.305);
    let body = json!({"rocket": alpha, "fields": {"rocket.cd": 0.9}}).to_string();
    let (status, text) = server.request(
        "POST",
        "/api/rocket/text",
        "application/json",
        body.as_bytes(),
    );
    assert_eq!(status, 200, "{text}");
    assert_eq!(text, alpha.replacen("\ncd = 0.75", "\ncd = 0.9", 1));
}

#[test]
fn a_log_is_compared_as_the_command_line_compares_it() {
    let server = Server::start(&[]);
    let example = "flights/bella-lui-2020/bella-lui";
    let log_path = "examples/flights/bella-lui-2020/bella_lui_flight_data_filtered.csv";
    let log = std::fs::read_to_string(repo(log_path)).unwrap();
    let boundary = "thrust-test-boundary";
    let mut body = String::new();
    for (name, value) in [
        ("rocket", text_of(example)),
        ("log", log),
        ("example", example.into()),
    ] {
        body.push_str(&format!(
            "--{boundary}\r\nContent-Disposition: form-data; name=\"{name}\"\r\n\r\n{value}\r\n"
        ));
    }
    body.push_str(&format!("--{boundary}--\r\n"));
    let content_type = format!("multipart/form-data; boundary={boundary}");
    let answered = server.json("POST", "/api/compare", &content_type, body.as_bytes());
    assert_eq!(
        answered["apogee_m"],
        cli_json(&[
            "sim",
            &format!("examples/{example}.toml"),
            "--format",
            "json"
        ])["apogee_m"]
    );
    let answered = server.json(
        "POST",
        "/api/compare?samples=true",
        &content_type,
        body.as_bytes(),
    );
    let expected = cli_json(&[
        "sim",
        &format!("examples/{example}.toml"),
        "--compare",
        log_path,
        "--format",
        "json",
    ]);
    let (got, want) = (&answered["report"]["comparison"], &expected["comparison"]);
    for field in [
        "measured_apogee_m",
        "simulated_apogee_m",
        "ascent_rms_m",
        "offset_s",
    ] {
        assert_eq!(got[field], want[field], "{field}");
    }
    assert!(answered["log"].as_array().unwrap().len() > 100);
}

#[test]
fn bad_requests_are_refused_with_why() {
    let server = Server::start(&[]);
    // A rocket file's error, with its position.
    let (status, text) = server.request(
        "POST",
        "/api/sim",
        "text/plain",
        b"[rocket]\ndry_mass_kg = -1\n",
    );
    assert_eq!(status, 400);
    let error: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        (&error["line"], &error["column"]),
        (&json!(2), &json!(15)),
        "{error}"
    );
    assert!(
        error["error"]
            .as_str()
            .unwrap()
            .contains("must be above 0 kg")
    );
    // No file on the server's disk is reachable: a motor file, a data file.
    let alpha = text_of("alpha_c6");
    for (rocket, named) in [
        (
            alpha.replace("name = \"C6-5\"", "file = \"/etc/passwd\""),
            "/etc/passwd",
        ),
        (
            alpha.replace("cd = 0.75", "cd_mach_file = \"../../Cargo.toml\""),
            "../../Cargo.toml",
        ),
    ] {
        let (status, text) = server.request("POST", "/api/sim", "text/plain", rocket.as_bytes());
        assert_eq!(status, 400, "{text}");
        assert!(text.contains(named), "{text}");
        assert!(text.contains("embedded example files"), "{text}");
    }
    // No JSON, no example.
    let (status, _) = server.request("POST", "/api/sim", "application/json", b"{not json");
    assert_eq!(status, 400);
    let body = json!({"rocket": alpha, "example": "../../etc"}).to_string();
    assert_eq!(
        server
            .request("POST", "/api/sim", "application/json", body.as_bytes())
            .0,
        400
    );
    // A body over 1 MiB.
    let big = vec![b'#'; (1 << 20) + 1];
    assert_eq!(
        server.request("POST", "/api/sim", "text/plain", &big).0,
        413
    );
    // And the server still answers.
    assert_eq!(
        server
            .request("POST", "/api/sim", "text/plain", alpha.as_bytes())
            .0,
        200
    );
}

#[test]
fn a_request_over_its_time_limit_is_a_503() {
    let server = Server::start(&["--request-timeout-s", "0.000001"]);
    let (status, text) = server.request(
        "POST",
        "/api/sim",
        "text/plain",
        text_of("suborbital-crew").as_bytes(),
    );
    assert_eq!(status, 503, "{text}");
    assert!(
        text.contains("longer than its") && text.contains("limit"),
        "{text}"
    );
}

#[test]
fn fifty_requests_at_once_and_a_storm_of_a_thousand() {
    let server = Server::start(&["--max-concurrent", "2"]);
    let alpha = text_of("alpha_c6");
    let apogee = number(&expected_alpha(), "apogee_m");
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..50)
            .map(|_| {
                scope.spawn(|| server.json("POST", "/api/sim", "text/plain", alpha.as_bytes()))
            })
            .collect();
        for handle in handles {
            assert_eq!(number(&handle.join().unwrap(), "apogee_m"), apogee);
        }
    });
    // A storm of small bounded requests (and some refused ones): the resident memory after
    // 1,000 stays within 10 MiB of that after 100.
    let mut after_100 = 0;
    for i in 0..1000 {
        let (status, _) = match i % 4 {
            0 => server.request("POST", "/api/sim", "text/plain", alpha.as_bytes()),
            1 => server.get("/api/motors?q=estes"),
            2 => server.request("POST", "/api/sim", "text/plain", b"[rocket]\n"),
            _ => server.get("/api/examples"),
        };
        assert!(
            status == 200 || (i % 4 == 2 && status == 400),
            "{i}: {status}"
        );
        if i == 99 {
            after_100 = server.resident_kib();
        }
    }
    let after_1000 = server.resident_kib();
    assert!(
        after_1000 < after_100 + 10 * 1024,
        "resident memory {after_100} KiB after 100 requests, {after_1000} KiB after 1,000"
    );
    assert_eq!(
        server
            .request("POST", "/api/sim", "text/plain", alpha.as_bytes())
            .0,
        200
    );
}

#[test]
fn the_page_flies_its_default_rocket_in_a_browser() {
    let server = Server::start(&[]);
    let (status, page) = server.get("/");
    assert_eq!(status, 200);
    assert!(page.contains("<script>") && !page.contains("http://") && !page.contains("https://"));
    let Some(browser) = crate::plots::chromium() else {
        return;
    };
    let sandbox = Sandbox::new();
    let dom = crate::plots::rendered_dom(
        &browser,
        &format!("http://{}/", server.address),
        &sandbox.path("chromium-profile"),
    );
    let apogee = number(&expected_alpha(), "apogee_m");
    assert!(
        dom.contains(&format!("{apogee:.1} m at")),
        "no apogee {apogee:.1} in the page"
    );
    assert!(dom.contains("Alpha on C6-5"));
}
