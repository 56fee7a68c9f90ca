//! What a user can do about a note or an error, in the words of the surface that shows it:
//! the core writes an [`Action`] into its texts as a marker, and each surface puts in its
//! words where its texts leave it ([`Surface::render`]), so no CLI flag reaches the page.

use std::borrow::Cow;
use std::fmt;

use super::sig;

pub(crate) const OPEN: char = '⟦';
const CLOSE: char = '⟧';

/// Something the user can do, written into a text with `{}`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// Give the gyro channels' unit, rad/s or mdps.
    GiveUnit,
    /// Say that the gyro channels are in rad/s.
    SayRadS,
    /// Check a channel's unit.
    CheckUnit,
    /// Leave a channel out.
    LeaveOut,
    /// Choose the channels to analyse.
    ChooseChannels,
    /// Choose another gyro output for the passport's files.
    ChooseOne,
    /// Choose one IMU topic or several.
    ChooseTopics,
    /// Fit the noise terms from this τ (s) up.
    FitFrom(f64),
    /// Choose the τ range of the fit.
    ChooseRange,
    /// Read a log above the surface's limit of values: a shorter or decimated one.
    Shorten,
}

impl Action {
    /// Every action but [`Action::FitFrom`].
    const PLAIN: [Action; 9] = [
        Action::GiveUnit,
        Action::SayRadS,
        Action::CheckUnit,
        Action::LeaveOut,
        Action::ChooseChannels,
        Action::ChooseOne,
        Action::ChooseTopics,
        Action::ChooseRange,
        Action::Shorten,
    ];

    /// The action a marker's inside names (its `Debug` form).
    fn parse(s: &str) -> Option<Action> {
        match s.strip_prefix("FitFrom(").and_then(|t| t.strip_suffix(')')) {
            Some(t) => t.parse().ok().map(Action::FitFrom),
            None => Self::PLAIN.into_iter().find(|a| format!("{a:?}") == s),
        }
    }
}

/// The marker that [`Surface::render`] replaces: `⟦GiveUnit⟧`, `⟦FitFrom(0.0782)⟧`.
impl fmt::Display for Action {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{OPEN}{self:?}{CLOSE}")
    }
}

/// Where a text is shown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// The `gyroarray` command: its flags.
    Cli,
    /// The page: its fields, lists and choices.
    Page,
}

impl Surface {
    /// This surface's words for `action`, with nothing JSON, CSV or HTML would escape.
    pub fn words(self, action: Action) -> String {
        let (cli, page) = match action {
            Action::GiveUnit => (
                "--units rad/s or mdps; the page's unit choice",
                "choose rad/s or mdps as the unit of the gyro channels",
            ),
            Action::SayRadS => (
                "--units rad/s, or the page's unit choice",
                "choose rad/s as the unit of the gyro channels",
            ),
            Action::CheckUnit => ("--units", "the unit of the gyro channels"),
            Action::LeaveOut => ("--columns, or untick it", "untick it in the channels found"),
            Action::ChooseChannels => (
                "with --columns (in the page: tick them)",
                "by ticking them in the channels found",
            ),
            Action::ChooseOne => (
                "choose one with --gyro",
                "choose one in the passport's “gyro output”",
            ),
            Action::ChooseTopics => (
                "--topic NAME, or several separated by commas",
                "tick them in the IMU topics in the file",
            ),
            Action::ChooseRange => (
                "--tau-min and --tau-max in the CLI, the τ fields on the page",
                "the fields “fit the noise terms from τ” and “fit them up to τ”",
            ),
            Action::Shorten => {
                return match self {
                    Surface::Cli => "split the log or decimate it".into(),
                    Surface::Page => format!(
                        "read it with the command line, whose gyroarray analyse FILE takes up to \
                         {} values, or cut the log to a shorter time range",
                        super::number(crate::model::MAX_RECORD_VALUES as f64, 3)
                    ),
                };
            }
            Action::FitFrom(t) => {
                let t = sig(t, 3);
                return match self {
                    Surface::Cli => format!("--tau-min {t} in the CLI, the τ fields on the page"),
                    Surface::Page => format!("{t} in the field “fit the noise terms from τ”"),
                };
            }
        };
        match self {
            Surface::Cli => cli,
            Surface::Page => page,
        }
        .into()
    }

    /// `text` with each [`Action`]'s marker replaced by this surface's words.
    pub fn render(self, text: &str) -> Cow<'_, str> {
        if !text.contains(OPEN) {
            return Cow::Borrowed(text);
        }
        let mut out = String::with_capacity(text.len());
        let mut rest = text;
        while let Some(i) = rest.find(OPEN) {
            out.push_str(&rest[..i]);
            let after = &rest[i + OPEN.len_utf8()..];
            let marked = after
                .find(CLOSE)
                .and_then(|j| Some((Action::parse(&after[..j])?, j)));
            match marked {
                Some((action, j)) => {
                    out.push_str(&self.words(action));
                    rest = &after[j + CLOSE.len_utf8()..];
                }
                None => {
                    out.push(OPEN);
                    rest = after;
                }
            }
        }
        out.push_str(rest);
        Cow::Owned(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn every() -> Vec<Action> {
        let mut all = Action::PLAIN.to_vec();
        all.push(Action::FitFrom(0.078_234));
        all
    }

    #[test]
    fn the_cli_names_its_flags() {
        let text = format!(
            "give it ({}); fit from there: {}",
            Action::GiveUnit,
            Action::FitFrom(0.078_234)
        );
        assert_eq!(
            Surface::Cli.render(&text),
            "give it (--units rad/s or mdps; the page's unit choice); fit from there: --tau-min \
             0.0782 in the CLI, the τ fields on the page"
        );
        // Every action but a shorter log has a flag; that one is done outside the tool.
        for a in every().into_iter().filter(|&a| a != Action::Shorten) {
            assert!(Surface::Cli.words(a).contains("--"), "{a:?}");
        }
    }

    #[test]
    fn a_log_above_the_page_s_limit_is_sent_to_the_command_line() {
        let e = crate::io::csv::CsvError::TooLarge {
            values: 60,
            limit: 50,
        }
        .to_string();
        assert_eq!(
            Surface::Cli.render(&e),
            "the file holds 60 values, above the limit of 50; split the log or decimate it"
        );
        let page = Surface::Page.render(&e);
        assert!(
            page.contains("gyroarray analyse FILE") && !page.contains("decimate"),
            "{page}"
        );
    }

    #[test]
    fn the_page_names_its_controls_and_no_flag() {
        let text = format!(
            "leave it out ({}) ⟦ ⟦Nothing⟧ ⟦{}",
            Action::LeaveOut,
            Action::ChooseTopics
        );
        assert_eq!(
            Surface::Page.render(&text),
            "leave it out (untick it in the channels found) ⟦ ⟦Nothing⟧ ⟦tick them in the IMU \
             topics in the file"
        );
        assert_eq!(
            Surface::Page.render(&Action::FitFrom(0.078_234).to_string()),
            "0.0782 in the field “fit the noise terms from τ”"
        );
        for a in every() {
            let words = Surface::Page.words(a);
            assert!(!words.contains("--"), "{a:?}: {words}");
        }
    }

    #[test]
    fn every_action_is_read_back_and_its_words_need_no_escaping() {
        for a in every() {
            assert_eq!(Action::parse(&format!("{a:?}")), Some(a));
            for s in [Surface::Cli, Surface::Page] {
                let words = s.words(a);
                assert!(
                    !words.contains(['"', '\\', '\n', '<', '&', OPEN]),
                    "{words}"
                );
            }
        }
        assert_eq!(Surface::Page.render("no marker"), "no marker");
    }
}
