//! A small TensorBoard event-file writer: TFRecord framing (length, masked CRC32C of the
//! length, data, masked CRC32C of the data) around hand-encoded `Event` protobufs
//! (`wall_time` = 1 double, `step` = 2 int64, `file_version` = 3 string, `summary` = 5;
//! `Summary.value` = 1; `Value.tag` = 1 string, `Value.simple_value` = 2 float).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// CRC32C (Castagnoli, reflected polynomial 0x82F63B78) of `data`.
pub fn crc32c(data: &[u8]) -> u32 {
    const fn table() -> [u32; 256] {
        let mut t = [0u32; 256];
        let mut i = 0;
        while i < 256 {
            let mut c = i as u32;
            let mut k = 0;
            while k < 8 {
                c = if c & 1 != 0 {
                    (c >> 1) ^ 0x82F6_3B78
                } else {
                    c >> 1
                };
                k += 1;
            }
            t[i] = c;
            i += 1;
        }
        t
    }
    const TABLE: [u32; 256] = table();
    let mut crc = !0u32;
    for &b in data {
        crc = TABLE[((crc ^ u32::from(b)) & 0xFF) as usize] ^ (crc >> 8);
    }
    !crc
}

/// TFRecord's masked CRC: `((crc >> 15) | (crc << 17)) + 0xa282ead8`.
pub fn masked_crc32c(data: &[u8]) -> u32 {
    let crc = crc32c(data);
    (crc.rotate_right(15)).wrapping_add(0xa282_ead8)
}

fn varint(mut v: u64, out: &mut Vec<u8>) {
    while v >= 0x80 {
        out.push((v as u8) | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

fn len_delimited(field: u32, bytes: &[u8], out: &mut Vec<u8>) {
    varint(u64::from(field << 3 | 2), out);
    varint(bytes.len() as u64, out);
    out.extend_from_slice(bytes);
}

/// The protobuf bytes of an `Event` holding one scalar.
pub fn scalar_event(wall_time: f64, step: i64, tag: &str, value: f32) -> Vec<u8> {
    let mut v = Vec::new();
    len_delimited(1, tag.as_bytes(), &mut v);
    v.push(2 << 3 | 5);
    v.extend_from_slice(&value.to_le_bytes());
    let mut summary = Vec::new();
    len_delimited(1, &v, &mut summary);
    let mut event = Vec::new();
    event.push(1 << 3 | 1);
    event.extend_from_slice(&wall_time.to_le_bytes());
    event.push(2 << 3);
    varint(step as u64, &mut event);
    len_delimited(5, &summary, &mut event);
    event
}

/// The protobuf bytes of the first `Event` of a file (`file_version = "brain.Event:2"`).
pub fn version_event(wall_time: f64) -> Vec<u8> {
    let mut event = Vec::new();
    event.push(1 << 3 | 1);
    event.extend_from_slice(&wall_time.to_le_bytes());
    len_delimited(3, b"brain.Event:2", &mut event);
    event
}

/// One TFRecord around `data`.
pub fn tfrecord(data: &[u8], out: &mut Vec<u8>) {
    let len = (data.len() as u64).to_le_bytes();
    out.extend_from_slice(&len);
    out.extend_from_slice(&masked_crc32c(&len).to_le_bytes());
    out.extend_from_slice(data);
    out.extend_from_slice(&masked_crc32c(data).to_le_bytes());
}

/// Appends scalar events to `events.out.tfevents.<time>.armgym` in a directory.
#[derive(Debug)]
pub struct EventWriter {
    path: PathBuf,
    file: BufWriter<File>,
    scratch: Vec<u8>,
}

fn now() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}

impl EventWriter {
    /// A new event file in `dir` (created if missing).
    pub fn create(dir: &Path) -> std::io::Result<Self> {
        std::fs::create_dir_all(dir)?;
        let t = now();
        let mut n = 0;
        let path = loop {
            let p = dir.join(format!(
                "events.out.tfevents.{}.armgym.{}.{n}",
                t as u64,
                std::process::id()
            ));
            if !p.exists() {
                break p;
            }
            n += 1;
        };
        let mut w = Self {
            file: BufWriter::new(File::create(&path)?),
            path,
            scratch: Vec::new(),
        };
        w.write_event(&version_event(t))?;
        w.flush()?;
        Ok(w)
    }

    /// The file written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn write_event(&mut self, event: &[u8]) -> std::io::Result<()> {
        self.scratch.clear();
        tfrecord(event, &mut self.scratch);
        self.file.write_all(&self.scratch)
    }

    /// Writes one scalar.
    pub fn scalar(&mut self, tag: &str, step: u64, value: f64) -> std::io::Result<()> {
        self.write_event(&scalar_event(now(), step as i64, tag, value as f32))
    }

    /// Flushes to the file.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

/// A decoded scalar, for tests and readers: (step, tag, value).
pub fn read_scalars(bytes: &[u8]) -> Result<Vec<(i64, String, f32)>, String> {
    let mut out = Vec::new();
    let mut at = 0;
    while at < bytes.len() {
        if bytes.len() < at + 12 {
            return Err("truncated record header".into());
        }
        let len_bytes = &bytes[at..at + 8];
        let len = u64::from_le_bytes(len_bytes.try_into().expect("8")) as usize;
        let crc = u32::from_le_bytes(bytes[at + 8..at + 12].try_into().expect("4"));
        if crc != masked_crc32c(len_bytes) {
            return Err("bad length CRC".into());
        }
        let data = bytes
            .get(at + 12..at + 12 + len)
            .ok_or("truncated record data")?;
        let dcrc = bytes
            .get(at + 12 + len..at + 16 + len)
            .ok_or("truncated record CRC")?;
        if u32::from_le_bytes(dcrc.try_into().expect("4")) != masked_crc32c(data) {
            return Err("bad data CRC".into());
        }
        at += 16 + len;
        if let Some(s) = decode_event(data)? {
            out.push(s);
        }
    }
    Ok(out)
}

fn read_varint(b: &[u8], at: &mut usize) -> Result<u64, String> {
    let mut v = 0u64;
    let mut shift = 0;
    loop {
        let byte = *b.get(*at).ok_or("truncated varint")?;
        *at += 1;
        v |= u64::from(byte & 0x7F) << shift;
        if byte & 0x80 == 0 {
            return Ok(v);
        }
        shift += 7;
    }
}

/// Iterates over (field, wire type, payload) of a message.
fn fields(b: &[u8]) -> Result<Vec<(u32, &[u8])>, String> {
    let mut out = Vec::new();
    let mut at = 0;
    while at < b.len() {
        let key = read_varint(b, &mut at)?;
        let (field, wire) = ((key >> 3) as u32, key & 7);
        let start = at;
        match wire {
            0 => {
                read_varint(b, &mut at)?;
            }
            1 => at += 8,
            5 => at += 4,
            2 => {
                let len = read_varint(b, &mut at)? as usize;
                let s = at;
                at += len;
                out.push((field, b.get(s..at).ok_or("truncated field")?));
                continue;
            }
            _ => return Err(format!("unsupported wire type {wire}")),
        }
        out.push((field, b.get(start..at).ok_or("truncated field")?));
    }
    Ok(out)
}

fn decode_event(b: &[u8]) -> Result<Option<(i64, String, f32)>, String> {
    let mut step = 0i64;
    let mut scalar = None;
    for (field, payload) in fields(b)? {
        match field {
            2 => step = read_varint(payload, &mut 0)? as i64,
            5 => {
                for (f, value) in fields(payload)? {
                    if f != 1 {
                        continue;
                    }
                    let (mut tag, mut v) = (String::new(), f32::NAN);
                    for (vf, vp) in fields(value)? {
                        match vf {
                            1 => tag = String::from_utf8_lossy(vp).into_owned(),
                            2 => v = f32::from_le_bytes(vp.try_into().map_err(|_| "float")?),
                            _ => {}
                        }
                    }
                    scalar = Some((tag, v));
                }
            }
            _ => {}
        }
    }
    Ok(scalar.map(|(t, v)| (step, t, v)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32c_known_vectors() {
        // RFC 3720 B.4 / the standard check value.
        assert_eq!(crc32c(b"123456789"), 0xE306_9283);
        assert_eq!(crc32c(&[0u8; 32]), 0x8A91_36AA);
        assert_eq!(crc32c(&[0xFFu8; 32]), 0x62A8_AB43);
        // TFRecord's mask of the check value: rotate right by 15, add 0xa282ead8.
        assert_eq!(masked_crc32c(b"123456789"), 0xC78A_B0E5);
    }

    #[test]
    fn written_events_decode_back() {
        let dir = std::env::temp_dir().join(format!("armgym-tb-{}", std::process::id()));
        let mut w = EventWriter::create(&dir).unwrap();
        w.scalar("rollout/success_rate", 100, 0.5).unwrap();
        w.scalar("train/critic_loss", 300_000, -1.25).unwrap();
        w.flush().unwrap();
        let bytes = std::fs::read(w.path()).unwrap();
        let scalars = read_scalars(&bytes).unwrap();
        assert_eq!(
            scalars,
            vec![
                (100, "rollout/success_rate".to_string(), 0.5),
                (300_000, "train/critic_loss".to_string(), -1.25)
            ]
        );
        // A flipped byte is caught by the CRC.
        let mut bad = bytes.clone();
        let last = bad.len() - 6;
        bad[last] ^= 1;
        assert!(read_scalars(&bad).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
