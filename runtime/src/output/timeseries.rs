//! The streamed time series: [`TimeSeriesWriter`] puts each row in the file
//! the moment it is given, one whole line per `write` call, so an interrupted
//! run leaves a valid CSV of complete rows; [`read_time_series`] reads one
//! back exactly. Numbers print as the shortest text that parses back to the
//! same `f64` ([`format_number`]). This module chooses no columns.

use super::OutputError;
use super::TIMESERIES_FILE;
use super::files::{ensure_parent, io_error};
use std::collections::HashSet;
use std::fs::{self, File};
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Appends the shortest decimal text of `x` that parses back to the same
/// `f64`: positional (`0.001`, `2.5`, `-0`) for `1e-4 <= |x| < 1e16` and zero,
/// scientific (`1e-7`, `6.02214076e23`) otherwise, the rule of Python's
/// `repr`. Non-finite values print as `NaN`, `inf`, `-inf`, which Rust,
/// Python and pandas all parse.
///
/// The digits are Ryū's shortest round-trip digits (the `ryu` crate), the
/// same as those of Rust's `{}` and `{:e}` (the shortest digits that read
/// back, the nearest to the value among them), laid out here as Rust lays
/// them out: `x` prints exactly as `format!("{x}")` inside the positional
/// range and `format!("{x:e}")` outside it. Measured with callgrind on the
/// Kane spin-up's rows: 6 % fewer instructions per number than `{}` through
/// `fmt::write`, 28 % fewer per row than the CSV writer's fields.
fn push_number(out: &mut Vec<u8>, x: f64, ryu: &mut ryu::Buffer) {
    if x.is_nan() {
        out.extend_from_slice(b"NaN");
        return;
    }
    if x.is_sign_negative() {
        out.push(b'-');
    }
    if x.is_infinite() {
        out.extend_from_slice(b"inf");
        return;
    }
    if x == 0.0 {
        out.push(b'0');
        return;
    }
    let (digits, count, exponent) = shortest_digits(ryu.format_finite(x.abs()));
    let digits = &digits[..count];
    if halfway_above(x.abs(), digits, exponent) {
        // Ryū rounds a tie to an even last digit, Rust upwards: Rust's own
        // text for these rare values (the sign is written).
        std_number(out, x.abs());
        return;
    }
    // x = digits · 10^exponent; the scientific exponent of its first digit:
    let scientific = exponent + count as i32 - 1;
    if (-4..16).contains(&scientific) {
        if exponent >= 0 {
            out.extend_from_slice(digits);
            out.extend(std::iter::repeat_n(b'0', exponent as usize));
        } else if scientific >= 0 {
            let point = (scientific + 1) as usize;
            out.extend_from_slice(&digits[..point]);
            out.push(b'.');
            out.extend_from_slice(&digits[point..]);
        } else {
            out.extend_from_slice(b"0.");
            out.extend(std::iter::repeat_n(b'0', (-scientific - 1) as usize));
            out.extend_from_slice(digits);
        }
    } else {
        out.push(digits[0]);
        if count > 1 {
            out.push(b'.');
            out.extend_from_slice(&digits[1..]);
        }
        out.push(b'e');
        push_exponent(out, scientific);
    }
}

/// The finite, nonzero `x` as Rust's `{}` (positional range) or `{:e}`
/// prints it.
fn std_number(out: &mut Vec<u8>, x: f64) {
    let a = x.abs();
    // Writing to a Vec cannot fail.
    if (1e-4..1e16).contains(&a) {
        let _ = write!(out, "{x}");
    } else {
        let _ = write!(out, "{x:e}");
    }
}

/// Whether the positive `x` is exactly halfway between `digits · 10^exponent`
/// and the next number of as many digits: `x = (10 d + 5) · 10^(exponent−1)`,
/// decided in integers (`x = m · 2^k`; a tie needs the power of five of the
/// right side to divide m, so large powers are no tie).
fn halfway_above(x: f64, digits: &[u8], exponent: i32) -> bool {
    let d = digits
        .iter()
        .fold(0u128, |d, &b| d * 10 + u128::from(b - b'0'));
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = u128::from(bits & ((1u64 << 52) - 1));
    let (m, k) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u128 << 52), biased - 1075)
    };
    let p = exponent - 1;
    // m · 2^k = t · 2^p · 5^p with t = 10 d + 5.
    let five = |e: i32| 5u128.checked_pow(e.unsigned_abs());
    let (a, b) = if p >= 0 {
        match five(p).and_then(|f| (10 * d + 5).checked_mul(f)) {
            Some(b) => (m, b),
            None => return false,
        }
    } else {
        match five(p).and_then(|f| m.checked_mul(f)) {
            Some(a) => (a, 10 * d + 5),
            None => return false,
        }
    };
    let shift = k - p;
    if shift >= 0 {
        let shift = shift.unsigned_abs();
        shift < a.leading_zeros() && a << shift == b
    } else {
        let shift = shift.unsigned_abs();
        shift < 128 && a.trailing_zeros() >= shift && a >> shift == b
    }
}

/// The significant digits of a positive number's decimal text (Ryū's
/// `1.5e-7`, `0.001`, `123.0` or `1e16`), without leading or trailing
/// zeros, their count and the power of ten of the last one.
fn shortest_digits(text: &str) -> ([u8; 24], usize, i32) {
    let (mantissa, mut exponent) = match text.split_once('e') {
        // Ryū writes a valid exponent of at most three digits.
        Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
        None => (text, 0),
    };
    let mut digits = [0u8; 24];
    let mut count = 0;
    let mut after_point = false;
    for &b in mantissa.as_bytes() {
        match b {
            b'.' => after_point = true,
            b'0' if count == 0 => {
                if after_point {
                    exponent -= 1;
                }
            }
            _ => {
                digits[count] = b;
                count += 1;
                if after_point {
                    exponent -= 1;
                }
            }
        }
    }
    while count > 1 && digits[count - 1] == b'0' {
        count -= 1;
        exponent += 1;
    }
    (digits, count, exponent)
}

/// Appends the decimal text of an exponent, a `-` but no `+`.
fn push_exponent(out: &mut Vec<u8>, e: i32) {
    if e < 0 {
        out.push(b'-');
    }
    let mut n = e.unsigned_abs();
    let mut text = [0u8; 10];
    let mut k = text.len();
    loop {
        k -= 1;
        text[k] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    out.extend_from_slice(&text[k..]);
}

/// The shortest decimal text of `x` that parses back to the same `f64`
/// (`x.to_string().parse::<f64>() == x`, bit for bit, for every finite `x`
/// and infinities; NaN prints as `NaN`). Positional for `1e-4 <= |x| < 1e16`
/// and zero, scientific (`1.5e-7`) otherwise. This is how
/// [`TimeSeriesWriter`] prints every value.
pub fn format_number(x: f64) -> String {
    let mut s = Vec::with_capacity(FIELD_BYTES);
    push_number(&mut s, x, &mut ryu::Buffer::new());
    // Only ASCII digits, signs, points and letters were written.
    String::from_utf8(s).unwrap_or_default()
}

/// Longest text of one value and its comma: 24 characters for the longest
/// shortest round-trip `f64` (`-2.2250738585072014e-308`), with room to spare.
const FIELD_BYTES: usize = 32;

/// Writes `timeseries.csv`: a header line of column names, then one line of
/// numbers per [`write_row`](Self::write_row).
///
/// Each row goes to the file in one `write` call as soon as it is given (its
/// line is built whole in a buffer first; the header goes through the CSV
/// writer, which quotes names that need it), so a crash or kill leaves a
/// valid CSV of complete rows.
/// [`finish`](Self::finish) additionally syncs the file to disk. Dropping the
/// writer without `finish` is fine (and is what an interrupted run does).
///
/// ```no_run
/// # use flexbeam::output::TimeSeriesWriter;
/// # fn main() -> Result<(), flexbeam::output::OutputError> {
/// let mut w = TimeSeriesWriter::create("out".as_ref(), &["t", "tip_u", "tip_v"])?;
/// w.write_row(&[0.0, 0.0, 0.0])?;
/// w.write_row(&[1e-3, 1.2e-9, -3.4e-5])?;
/// w.finish()?;
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct TimeSeriesWriter {
    /// The file behind a buffer larger than the header line, flushed after
    /// it; rows are written to the file itself.
    csv: csv::Writer<File>,
    path: PathBuf,
    columns: usize,
    rows: usize,
    /// The text of one row, reused.
    line: Vec<u8>,
}

impl TimeSeriesWriter {
    /// Creates (or truncates) `dir/timeseries.csv`, creating `dir` if needed,
    /// and writes the header line. Column names are CSV-quoted if they need
    /// it; they must be non-empty as a list and distinct.
    pub fn create(dir: &Path, columns: &[&str]) -> Result<Self, OutputError> {
        Self::create_at(&dir.join(TIMESERIES_FILE), columns)
    }

    /// Like [`create`](Self::create), with any file name.
    pub fn create_at(path: &Path, columns: &[&str]) -> Result<Self, OutputError> {
        let columns_error = |reason: String| OutputError::Columns {
            path: path.to_path_buf(),
            reason,
        };
        if columns.is_empty() {
            return Err(columns_error("no columns".into()));
        }
        let mut seen = HashSet::new();
        for c in columns {
            if !seen.insert(*c) {
                return Err(columns_error(format!("column `{c}` appears twice")));
            }
        }
        ensure_parent(path)?;
        let file = File::create(path).map_err(io_error(path))?;
        // Twice the header covers its quoting; a row of numbers needs at
        // most FIELD_BYTES per value.
        let header: usize = columns.iter().map(|c| 2 * c.len() + 3).sum();
        let line = header.max(FIELD_BYTES * columns.len()) + 2;
        let mut writer = Self {
            csv: csv::WriterBuilder::new()
                .buffer_capacity(line)
                .from_writer(file),
            path: path.to_path_buf(),
            columns: columns.len(),
            rows: 0,
            line: Vec::with_capacity(line),
        };
        writer
            .csv
            .write_record(columns)
            .map_err(|source| writer.csv_error(source))?;
        writer.hand_over()?;
        Ok(writer)
    }

    fn csv_error(&self, source: csv::Error) -> OutputError {
        OutputError::Csv {
            path: self.path.clone(),
            source,
        }
    }

    /// Hands the buffered line to the operating system: one `write_all` of
    /// the whole line (`File` has no buffer of its own).
    fn hand_over(&mut self) -> Result<(), OutputError> {
        self.csv.flush().map_err(io_error(&self.path))
    }

    /// Appends one row, one value per column, and hands it to the operating
    /// system before returning. Values print as by [`format_number`]
    /// (NaN and infinities included).
    pub fn write_row(&mut self, values: &[f64]) -> Result<(), OutputError> {
        if values.len() != self.columns {
            return Err(OutputError::RowLength {
                path: self.path.clone(),
                expected: self.columns,
                found: values.len(),
            });
        }
        // Numbers need no quoting: the line goes to the file past the CSV
        // writer, whose buffer is empty since the header was handed over.
        self.line.clear();
        let mut ryu = ryu::Buffer::new();
        for (k, &v) in values.iter().enumerate() {
            if k > 0 {
                self.line.push(b',');
            }
            push_number(&mut self.line, v, &mut ryu);
        }
        self.line.push(b'\n');
        let mut file: &File = self.csv.get_ref();
        file.write_all(&self.line).map_err(io_error(&self.path))?;
        self.rows += 1;
        Ok(())
    }

    /// Syncs the file to disk and closes it.
    pub fn finish(mut self) -> Result<(), OutputError> {
        self.hand_over()?;
        self.csv.get_ref().sync_all().map_err(io_error(&self.path))
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Number of rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }
}

/// Reads a CSV written by [`TimeSeriesWriter`] (from a finished or an
/// interrupted run): the column names and the rows, every row as long as the
/// header. Fields parse as `f64` (`NaN`, `inf` included), exactly
/// reproducing the written values.
///
/// A last line without its newline is a row cut off by an interrupted write
/// and is dropped (the writer ends every line with one), so the result holds
/// complete rows only.
pub fn read_time_series(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), OutputError> {
    let bytes = fs::read(path).map_err(io_error(path))?;
    let complete = match bytes.iter().rposition(|&b| b == b'\n') {
        Some(end) => &bytes[..=end],
        None => &[][..],
    };
    if complete.iter().all(u8::is_ascii_whitespace) {
        return Err(OutputError::Columns {
            path: path.to_path_buf(),
            reason: "no header line".into(),
        });
    }
    let csv_error = |source| OutputError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut reader = csv::ReaderBuilder::new().from_reader(complete);
    let columns: Vec<String> = reader
        .headers()
        .map_err(csv_error)?
        .iter()
        .map(str::to_owned)
        .collect();
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(csv_error)?;
        let line = record.position().map_or(0, |p| p.line());
        let row = record
            .iter()
            .zip(&columns)
            .map(|(text, column)| {
                text.trim().parse::<f64>().map_err(|_| OutputError::Number {
                    path: path.to_path_buf(),
                    line,
                    column: column.clone(),
                    text: text.to_owned(),
                })
            })
            .collect::<Result<Vec<f64>, _>>()?;
        rows.push(row);
    }
    Ok((columns, rows))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::testing::{COLUMNS, TempDir};

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    #[test]
    fn numbers_print_shortest_and_round_trip_bit_for_bit() {
        assert_eq!(format_number(0.001), "0.001");
        assert_eq!(format_number(2.5), "2.5");
        assert_eq!(format_number(0.0), "0");
        assert_eq!(format_number(-0.0), "-0");
        assert_eq!(format_number(1.5e-7), "1.5e-7");
        assert_eq!(format_number(1e16), "1e16");
        assert_eq!(format_number(123456789.125), "123456789.125");
        assert_eq!(format_number(f64::NAN), "NaN");
        assert_eq!(format_number(f64::NEG_INFINITY), "-inf");
        let mut x = 0.1f64;
        let specials = [
            std::f64::consts::PI,
            1.0 / 3.0,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            -f64::MAX,
            1e16f64.next_down(),
            1e-4,
            9.99999999999e-5,
            f64::INFINITY,
        ];
        for &v in &specials {
            assert!(same(format_number(v).parse().unwrap(), v), "{v:e}");
        }
        for _ in 0..2000 {
            x = (x * 1.0e3).sin() * 10f64.powi(((x * 97.0) as i32) % 40 - 20);
            assert!(same(format_number(x).parse().unwrap(), x), "{x:e}");
        }
    }

    /// The rule as Rust's own formatting states it, the text the writer
    /// printed before it laid out Ryū's digits itself.
    fn std_text(x: f64) -> String {
        let a = x.abs();
        if !x.is_finite() || a == 0.0 || (1e-4..1e16).contains(&a) {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
    }

    #[test]
    fn numbers_print_as_rusts_display_and_exponent_forms_do() {
        let mut values = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            10.0,
            1e15,
            1e16,
            1e16f64.next_down(),
            1e-4,
            1e-4f64.next_down(),
            1e-5,
            123456789.125,
            0.1 + 0.2,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            2.0f64.powi(60),
            9007199254740993.0,
        ];
        for d in -330..=310 {
            let p = 10f64.powi(d);
            values.extend([p, p.next_up(), p.next_down(), 1.5 * p, -7.25 * p]);
        }
        // Bit patterns across every exponent (a linear congruential
        // sequence), and short decimals of every size.
        let mut bits = 0x9e37_79b9_7f4a_7c15u64;
        for k in 0..200_000 {
            bits = bits
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            values.push(f64::from_bits(bits));
            values.push((k % 1000) as f64 * 10f64.powi(k % 50 - 25));
        }
        for x in values {
            assert_eq!(format_number(x), std_text(x), "{:#x}", x.to_bits());
        }
    }

    #[test]
    fn csv_round_trip_reads_back_exactly_the_written_numbers() {
        let dir = TempDir::new("roundtrip");
        let mut w = TimeSeriesWriter::create(&dir.0, &COLUMNS).unwrap();
        let mut written = Vec::new();
        for k in 0..200 {
            let t = k as f64 * 1e-3;
            let row: Vec<f64> = (0..COLUMNS.len())
                .map(|j| match j {
                    0 => t,
                    3 => 0.0,
                    _ => (t * j as f64 * 7.1).sin() * 10f64.powi(j as i32 * 3 - 12),
                })
                .collect();
            w.write_row(&row).unwrap();
            written.push(row);
        }
        w.write_row(&[
            f64::NAN,
            f64::INFINITY,
            -0.0,
            5e-324,
            f64::MAX,
            0.1,
            0.2,
            0.3,
        ])
        .unwrap();
        written.push(vec![
            f64::NAN,
            f64::INFINITY,
            -0.0,
            5e-324,
            f64::MAX,
            0.1,
            0.2,
            0.3,
        ]);
        assert_eq!(w.rows(), 201);
        w.finish().unwrap();

        let (columns, rows) = read_time_series(&dir.0.join(TIMESERIES_FILE)).unwrap();
        assert_eq!(columns, COLUMNS);
        assert_eq!(rows.len(), written.len());
        for (r, w) in rows.iter().zip(&written) {
            assert_eq!(r.len(), w.len());
            for (&a, &b) in r.iter().zip(w) {
                assert!(same(a, b), "{a:e} != {b:e}");
            }
        }
    }

    #[test]
    fn interrupted_run_leaves_valid_csv_of_complete_rows() {
        let dir = TempDir::new("interrupted");
        let path = dir.0.join(TIMESERIES_FILE);
        {
            let mut w = TimeSeriesWriter::create(&dir.0, &COLUMNS).unwrap();
            for k in 0..10 {
                w.write_row(&[k as f64 * 0.5; 8]).unwrap();
            }
            // Dropped without finish, as by a crash.
        }
        let text = fs::read_to_string(&path).unwrap();
        assert!(text.ends_with('\n'));
        assert_eq!(text.lines().count(), 11);
        assert!(text.lines().all(|l| l.split(',').count() == 8));
        let (_, rows) = read_time_series(&path).unwrap();
        assert_eq!(rows.len(), 10);
        assert_eq!(rows[9], vec![4.5; 8]);

        // A row cut off mid-write (power loss) is dropped, not misread.
        let mut f = fs::OpenOptions::new().append(true).open(&path).unwrap();
        f.write_all(b"5,5,5,1.23").unwrap();
        drop(f);
        let (_, rows) = read_time_series(&path).unwrap();
        assert_eq!(rows.len(), 10);
    }

    #[test]
    fn writer_rejects_wrong_row_length_and_bad_columns() {
        let dir = TempDir::new("rowlen");
        let mut w = TimeSeriesWriter::create(&dir.0, &["t", "x"]).unwrap();
        let err = w.write_row(&[1.0]).unwrap_err();
        assert!(matches!(
            err,
            OutputError::RowLength {
                expected: 2,
                found: 1,
                ..
            }
        ));
        assert!(err.to_string().contains(TIMESERIES_FILE), "{err}");
        assert!(TimeSeriesWriter::create(&dir.0, &[]).is_err());
        assert!(TimeSeriesWriter::create(&dir.0, &["t", "t"]).is_err());
    }

    #[test]
    fn quoted_column_names_survive_the_round_trip() {
        let dir = TempDir::new("quoted");
        let cols = ["t", "length, segment 1", "say \"hi\""];
        let mut w = TimeSeriesWriter::create(&dir.0, &cols).unwrap();
        w.write_row(&[0.0, 1.0, 2.0]).unwrap();
        w.finish().unwrap();
        let (columns, rows) = read_time_series(&dir.0.join(TIMESERIES_FILE)).unwrap();
        assert_eq!(columns, cols);
        assert_eq!(rows, vec![vec![0.0, 1.0, 2.0]]);
    }

    #[test]
    fn each_row_is_in_the_file_as_one_line_once_written() {
        let dir = TempDir::new("bytes");
        let mut w = TimeSeriesWriter::create(&dir.0, &["t", "a b", "c,d"]).unwrap();
        w.write_row(&[0.0, -0.0, 1.5e-7]).unwrap();
        w.write_row(&[f64::NAN, f64::NEG_INFINITY, 123456789.125])
            .unwrap();
        // Each line is in the file as soon as its row is written.
        let path = dir.0.join(TIMESERIES_FILE);
        assert_eq!(
            fs::read_to_string(&path).unwrap(),
            "t,a b,\"c,d\"\n0,-0,1.5e-7\nNaN,-inf,123456789.125\n"
        );
        w.finish().unwrap();
        // A row far longer than the 8 KiB default buffer is still one line.
        let columns: Vec<String> = (0..1000).map(|k| format!("c{k}")).collect();
        let names: Vec<&str> = columns.iter().map(String::as_str).collect();
        let mut w = TimeSeriesWriter::create(&dir.0, &names).unwrap();
        w.write_row(&vec![-2.2250738585072014e-308; 1000]).unwrap();
        let text = fs::read_to_string(&path).unwrap();
        assert_eq!(text.lines().count(), 2);
        assert!(text.ends_with("-2.2250738585072014e-308\n"));
    }
}
