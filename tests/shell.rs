//! `rta completions` and `rta man`: generated from the command line's definition, so each
//! names every command and flag rta has.

use crate::support::{rta, scratch, stderr, stdout};
use clap::CommandFactory;

/// The commands of `rta --help`, without `help`.
fn commands() -> Vec<String> {
    rta::cli::Cli::command()
        .get_subcommands()
        .map(|c| c.get_name().to_owned())
        .filter(|n| n != "help")
        .collect()
}

#[test]
fn completions_name_every_command_in_each_shells_syntax() {
    for (shell, opening) in
        [("bash", "_rta() {"), ("zsh", "#compdef rta"), ("fish", "complete -c rta")]
    {
        let o = rta(&["completions", shell]);
        assert!(o.status.success(), "{shell}: {}", stderr(&o));
        let text = stdout(&o);
        assert!(text.contains(opening), "{shell}: no {opening:?} in\n{text}");
        for c in commands() {
            assert!(text.contains(&c), "{shell}: the completions do not name {c}");
        }
        // A flag of a subcommand is completed too.
        assert!(text.contains("max-depth"), "{shell}: no --max-depth");
    }
    let o = rta(&["completions", "tcsh"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("invalid value 'tcsh' for '<SHELL>'"), "{}", stderr(&o));
}

#[test]
fn the_manual_has_a_page_per_command_with_its_flags() {
    let o = rta(&["man"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let page = stdout(&o);
    assert!(page.contains(".TH rta 1"), "{page}");
    for c in commands() {
        assert!(page.contains(&format!("rta\\-{c}")), "rta.1 does not list {c}");
    }
    let dir = scratch("man-pages");
    let o = rta(&["man", "-o", dir.to_str().unwrap_or_default()]);
    assert!(o.status.success(), "{}", stderr(&o));
    for c in commands() {
        let text = std::fs::read_to_string(dir.join(format!("rta-{c}.1"))).unwrap_or_default();
        assert!(text.contains(&format!(".TH rta-{c} 1")), "rta-{c}.1: {text:.200}");
    }
    let render = std::fs::read_to_string(dir.join("rta-render.1")).unwrap_or_default();
    assert!(render.contains("\\-\\-max\\-depth"), "rta-render.1 has no --max-depth");
    let o = rta(&["man", "-o", "no/such/dir"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o), "rta: no/such/dir: expected a directory for the pages\n");
}
