//! Opening something that is not a serial port says so, naming the path.

use std::time::Duration;

use khepera_robot::serial::open_port;

fn open_error(path: &str) -> String {
    match open_port(path, 38400, Duration::from_millis(100)) {
        Ok(_) => panic!("{path} opened as a serial port"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn dev_null_is_not_a_serial_port() {
    let text = open_error("/dev/null");
    assert!(text.contains("not a serial port"), "{text}");
    assert!(text.contains("a device that is not a terminal"), "{text}");
}

#[test]
fn a_regular_file_is_not_a_serial_port() {
    let file = std::env::temp_dir().join(format!("open-port-{}.txt", std::process::id()));
    std::fs::write(&file, "not a tty").unwrap();
    let path = file.to_str().unwrap().to_owned();
    let text = open_error(&path);
    std::fs::remove_file(&file).unwrap();
    assert!(text.contains("not a serial port"), "{text}");
    assert!(
        text.contains(&format!("{path} is a regular file")),
        "{text}"
    );
}

#[test]
fn a_missing_port_keeps_the_system_error() {
    let text = open_error("/dev/no-such-tty-here");
    assert!(!text.contains("not a serial port"), "{text}");
}
