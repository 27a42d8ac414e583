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

/// The file of `write_restart FILE` / `read_restart FILE` (mcdem's own format,
/// docs/deck-restart.md). LAMMPS' `%` (one file per process) and the keywords `fileper`,
/// `nfile` (multi-process files) are refused: mcdem is one process.
pub(super) fn restart_file(a: &mut Args, what: &str) -> Result<String, String> {
    let file = a.word("the restart file name")?.to_string();
    if file.contains('%') {
        return Err(format!(
            "{what} {file}: '%' (one file per process) is not supported; mcdem writes one file"
        ));
    }
    if what == "read_restart" && file.contains('*') {
        return Err(format!(
            "read_restart {file}: '*' (the file of the largest step) is not supported; name the file"
        ));
    }
    if let Some(w) = a.peek() {
        return Err(format!(
            "{what} keyword '{w}' is not supported (no keywords; LAMMPS' fileper and nfile are for multi-process runs)"
        ));
    }
    Ok(file)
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
        assert!(matches!(
            parse("write_restart post/die_*.restart"),
            Ok(Command::WriteRestart { file }) if file == "post/die_*.restart"
        ));
        assert!(matches!(
            parse("read_restart a.restart"),
            Ok(Command::ReadRestart { file }) if file == "a.restart"
        ));
        assert!(parse("read_restart a.*")
            .unwrap_err()
            .message
            .contains("'*'"));
        assert!(parse("write_restart a.%")
            .unwrap_err()
            .message
            .contains("'%'"));
        let e = parse("write_restart a.restart fileper 2").unwrap_err();
        assert!(e.message.contains("'fileper' is not supported"), "{e:?}");
        assert!(matches!(
            parse("reset_timestep 50000"),
            Ok(Command::ResetTimestep(50000))
        ));
        assert!(parse("reset_timestep -1").is_err());
    }
}
