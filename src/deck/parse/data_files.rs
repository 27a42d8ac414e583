//! `write_data` (`read_data` is with the set-up commands).

use super::*;

/// `write_data FILE [pair ii|ij]`. LIGGGHTS 3.8 also has `tag_offset N` (IDs shifted in the
/// file, plus a `max_tag` file); it is refused here, as are the later LAMMPS keywords
/// (`nocoeff`, `nofix`, `nolabelmap`, `types`), which LIGGGHTS 3.8 refuses too.
pub(super) fn write_data(a: &mut Args) -> Result<Command, String> {
    let file = a.word("the data file name")?.to_string();
    while let Some(w) = a.peek() {
        match w {
            "pair" => {
                a.i += 1;
                a.keyword("write_data pair", &["ii", "ij"])?;
            }
            "tag_offset" => {
                return Err(
                    "write_data keyword 'tag_offset' is not supported (supported: pair ii|ij)"
                        .into(),
                )
            }
            _ => {
                return Err(format!(
                    "write_data keyword '{w}' is not supported (supported: pair ii|ij; LIGGGHTS 3.8 also has tag_offset)"
                ))
            }
        }
    }
    Ok(Command::WriteData { file })
}

/// `write_restart` and `read_restart` are refused: LIGGGHTS' restart files are a binary dump
/// of its own objects, and mcdem has no restart format of its own.
pub(super) fn restart_refused() -> String {
    "restart files are not supported; carry a state between runs or engines with write_data and read_data (positions, velocities, spins; no contact history: docs/die.md)".into()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(line: &str) -> Result<Command, CommandError> {
        let words: Vec<String> = line.split_whitespace().map(String::from).collect();
        parse_command(&words)
    }

    #[test]
    fn write_data_takes_a_file_and_pair() {
        let file = |c| match c {
            Ok(Command::WriteData { file }) => file,
            other => panic!("{other:?}"),
        };
        assert_eq!(file(parse("write_data post/die_*.data")), "post/die_*.data");
        assert_eq!(file(parse("write_data a.data pair ij")), "a.data");
        let e = parse("write_data a.data pair xx").unwrap_err();
        assert!(e.message.contains("unknown write_data pair 'xx'"), "{e:?}");
        let e = parse("write_data a.data nocoeff").unwrap_err();
        assert_eq!(e.command, "write_data");
        assert!(e.message.contains("'nocoeff' is not supported"), "{e:?}");
        let e = parse("write_data a.data tag_offset 10").unwrap_err();
        assert!(e.message.contains("'tag_offset' is not supported"), "{e:?}");
        assert!(parse("write_data").unwrap_err().message.contains("missing"));
        let e = parse("write_restart post/die.restart").unwrap_err();
        assert_eq!(e.command, "write_restart");
        assert!(
            e.message.contains("use write_data") || e.message.contains("with write_data"),
            "{e:?}"
        );
        assert!(parse("read_restart a.restart").is_err());
    }
}
