//! Reading and writing Gambit's strategic-form file format (`.nfg`, `NFG 1 R`).
//!
//! Both forms Gambit writes are supported:
//!
//! * the **payoff-list** form, `NFG 1 R "title" { "P1" "P2" } { 3 2 }` followed by the
//!   payoffs of every player at every profile;
//! * the **outcome-list** form, with strategy names `{ { "s1" "s2" } { "t1" "t2" } }`, a
//!   list of outcomes `{ "name" 1, -2 }` and one outcome number per profile (0 is the
//!   null outcome, paying 0 to all).
//!
//! Payoffs may be integers, decimals (with exponents) or rationals `p/q`; NaN and
//! infinities are refused.
//!
//! # Profile order
//!
//! In `.nfg` files the **first** player's strategy varies fastest; this crate's
//! [`crate::ProfileSpace`] numbers profiles with the **last** player fastest. The reader
//! and writers convert. `.nfg` files hold payoffs (maximised); games here hold costs, so
//! `cost = −payoff` both ways.
//!
//! # Examples
//!
//! ```
//! use sweep_game::{nfg, Game, Limits};
//! let text = r#"NFG 1 R "Prisoner's dilemma" { "Row" "Column" } { 2 2 }
//! ""
//! -1 -1  0 -3  -3 0  -2 -2
//! "#;
//! let file = nfg::parse(text, &Limits::default())?;
//! // first player fastest: the second profile listed is (row 1, column 0)
//! assert_eq!(file.game.cost(0, &[1, 0]), 0.0);
//! assert_eq!(file.game.cost(1, &[1, 0]), 3.0);
//! let again = nfg::parse(&nfg::write(&file.game, "pd", nfg::NfgForm::Outcomes, &Limits::default())?, &Limits::default())?;
//! assert_eq!(again.game, file.game);
//! # Ok::<(), sweep_game::Error>(())
//! ```

use std::fmt::Write as _;

use crate::error::Error;
use crate::game::{DenseGame, Game};
use crate::solver::Limits;
use crate::space::ProfileSpace;

/// A game read from an `.nfg` file, with its names.
#[derive(Debug, Clone, PartialEq)]
pub struct NfgFile {
    /// The game's title.
    pub title: String,
    /// The comment (empty if none).
    pub comment: String,
    /// Player names.
    pub players: Vec<String>,
    /// Strategy names per player (Gambit's defaults "1", "2", … for the payoff-list
    /// form).
    pub strategies: Vec<Vec<String>>,
    /// The game, in cost form (cost = −payoff).
    pub game: DenseGame,
}

/// Which of Gambit's two layouts to write.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum NfgForm {
    /// Strategy counts and a flat payoff list.
    Payoffs,
    /// Strategy names, one outcome per profile, and the outcome numbers (what Gambit
    /// itself writes).
    #[default]
    Outcomes,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Tok<'a> {
    Open,
    Close,
    Comma,
    /// a quoted string, still escaped, without its quotes
    Str(&'a str),
    Word(&'a str),
}

#[derive(Debug, Clone, Copy)]
struct Token<'a> {
    tok: Tok<'a>,
    line: usize,
    column: usize,
}

fn err(line: usize, column: usize, message: impl Into<String>) -> Error {
    Error::Nfg {
        line,
        column,
        message: message.into(),
    }
}

fn unescape(raw: &str) -> String {
    let mut out = String::with_capacity(raw.len());
    let mut chars = raw.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            if let Some(e) = chars.next() {
                out.push(e);
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// A streaming tokenizer: tokens borrow from the text, nothing is stored.
struct Lexer<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
    column: usize,
}

impl<'a> Lexer<'a> {
    fn bump(&mut self) -> Option<u8> {
        let b = *self.text.as_bytes().get(self.pos)?;
        self.pos += 1;
        if b == b'\n' {
            self.line += 1;
            self.column = 1;
        } else if b & 0xC0 != 0x80 {
            // count characters, not UTF-8 continuation bytes
            self.column += 1;
        }
        Some(b)
    }

    fn peek_byte(&self) -> Option<u8> {
        self.text.as_bytes().get(self.pos).copied()
    }

    fn next_token(&mut self) -> Result<Option<Token<'a>>, Error> {
        while self.peek_byte().is_some_and(|b| b.is_ascii_whitespace()) {
            self.bump();
        }
        let (line, column) = (self.line, self.column);
        let Some(b) = self.peek_byte() else {
            return Ok(None);
        };
        let tok = match b {
            b'{' | b'}' | b',' => {
                self.bump();
                match b {
                    b'{' => Tok::Open,
                    b'}' => Tok::Close,
                    _ => Tok::Comma,
                }
            }
            b'"' => {
                self.bump();
                let start = self.pos;
                loop {
                    match self.bump() {
                        None => return Err(err(line, column, "unterminated string")),
                        Some(b'"') => break,
                        Some(b'\\') => {
                            if self.bump().is_none() {
                                return Err(err(line, column, "unterminated string"));
                            }
                        }
                        Some(_) => {}
                    }
                }
                Tok::Str(&self.text[start..self.pos - 1])
            }
            _ => {
                let start = self.pos;
                while self.peek_byte().is_some_and(|c| {
                    !(c.is_ascii_whitespace() || matches!(c, b'{' | b'}' | b',' | b'"'))
                }) {
                    self.bump();
                }
                Tok::Word(&self.text[start..self.pos])
            }
        };
        Ok(Some(Token { tok, line, column }))
    }
}

/// The one-token lookahead of [`Parser`].
#[derive(Clone, Copy)]
enum Lookahead<'a> {
    /// nothing read ahead yet
    Empty,
    /// the next token
    Token(Token<'a>),
    /// the end of the text
    End,
}

struct Parser<'a> {
    lexer: Lexer<'a>,
    peeked: Lookahead<'a>,
}

impl<'a> Parser<'a> {
    fn new(text: &'a str) -> Self {
        Self {
            lexer: Lexer {
                text,
                pos: 0,
                line: 1,
                column: 1,
            },
            peeked: Lookahead::Empty,
        }
    }

    fn peek(&mut self) -> Result<Option<Token<'a>>, Error> {
        match self.peeked {
            Lookahead::Token(t) => return Ok(Some(t)),
            Lookahead::End => return Ok(None),
            Lookahead::Empty => {}
        }
        let t = self.lexer.next_token()?;
        self.peeked = t.map_or(Lookahead::End, Lookahead::Token);
        Ok(t)
    }

    fn next(&mut self) -> Result<Option<Token<'a>>, Error> {
        let t = self.peek()?;
        if t.is_some() {
            self.peeked = Lookahead::Empty;
        }
        Ok(t)
    }

    fn here(&mut self) -> Result<(usize, usize), Error> {
        Ok(match self.peek()? {
            Some(t) => (t.line, t.column),
            None => (self.lexer.line, self.lexer.column),
        })
    }

    /// An error at the next token, naming what was found there.
    fn fail(&mut self, message: impl Into<String>) -> Error {
        let (line, column) = match self.here() {
            Ok(p) => p,
            Err(e) => return e,
        };
        let found = match self.peek() {
            Err(e) => return e,
            Ok(None) => "end of file".to_string(),
            Ok(Some(t)) => match t.tok {
                Tok::Open => "'{'".into(),
                Tok::Close => "'}'".into(),
                Tok::Comma => "','".into(),
                Tok::Str(s) => format!("string \"{s}\""),
                Tok::Word(w) => format!("'{w}'"),
            },
        };
        err(line, column, format!("{}, found {found}", message.into()))
    }

    fn is(&mut self, want: Tok<'_>) -> Result<bool, Error> {
        Ok(self.peek()?.is_some_and(|t| t.tok == want))
    }

    fn expect(&mut self, want: Tok<'_>, what: &str) -> Result<(), Error> {
        if self.is(want)? {
            self.next()?;
            Ok(())
        } else {
            Err(self.fail(format!("expected {what}")))
        }
    }

    fn string(&mut self, what: &str) -> Result<String, Error> {
        match self.peek()? {
            Some(Token {
                tok: Tok::Str(s), ..
            }) => {
                self.next()?;
                Ok(unescape(s))
            }
            _ => Err(self.fail(format!("expected {what}"))),
        }
    }

    /// Strings up to the next `}`, which is consumed; `what` names one in an error.
    fn strings_to_close(&mut self, what: &str) -> Result<Vec<String>, Error> {
        let mut out = Vec::new();
        while !self.is(Tok::Close)? {
            out.push(self.string(what)?);
        }
        self.next()?;
        Ok(out)
    }

    fn is_string(&mut self) -> Result<bool, Error> {
        Ok(matches!(
            self.peek()?,
            Some(Token {
                tok: Tok::Str(_),
                ..
            })
        ))
    }

    fn word(&mut self, what: &str) -> Result<&'a str, Error> {
        match self.peek()? {
            Some(Token {
                tok: Tok::Word(w), ..
            }) => {
                self.next()?;
                Ok(w)
            }
            _ => Err(self.fail(format!("expected {what}"))),
        }
    }

    /// A count: plain decimal digits only (no sign), fitting a `usize`.
    fn count(&mut self, what: &str) -> Result<usize, Error> {
        let (line, column) = self.here()?;
        let w = self.word(what)?;
        if !w.bytes().all(|b| b.is_ascii_digit()) {
            return Err(err(
                line,
                column,
                format!("expected {what} (decimal digits), found '{w}'"),
            ));
        }
        w.parse::<usize>().map_err(|_| {
            err(
                line,
                column,
                format!("expected {what}, found '{w}', which is too large"),
            )
        })
    }

    fn number(&mut self) -> Result<f64, Error> {
        let (line, column) = self.here()?;
        let w = self.word("a payoff")?;
        let v = parse_number(w)
            .ok_or_else(|| err(line, column, format!("'{w}' is not a finite number")))?;
        if v.abs() > MAX_PAYOFF_MAGNITUDE {
            return Err(err(
                line,
                column,
                format!("payoff '{w}' exceeds {MAX_PAYOFF_MAGNITUDE:e} in magnitude"),
            ));
        }
        Ok(v)
    }
}

fn parse_number(w: &str) -> Option<f64> {
    let plain = |s: &str| -> Option<f64> {
        let first = s.chars().next()?;
        if !(first.is_ascii_digit() || matches!(first, '-' | '+' | '.')) {
            return None;
        }
        if s.chars()
            .any(|ch| ch.is_ascii_alphabetic() && ch != 'e' && ch != 'E')
        {
            return None;
        }
        s.parse::<f64>().ok().filter(|v| v.is_finite())
    };
    match w.split_once('/') {
        Some((p, q)) => {
            let (p, q) = (plain(p)?, plain(q)?);
            (q != 0.0).then(|| p / q).filter(|v| v.is_finite())
        }
        None => plain(w),
    }
}

/// Payoffs larger than this in magnitude are refused: the solvers take differences and
/// squares of payoffs and of sums of them, which must stay finite.
pub const MAX_PAYOFF_MAGNITUDE: f64 = 1e100;

/// Reads an `.nfg` file (either form), refusing more than `limits.max_profiles`
/// profiles or `limits.max_payoffs` payoff entries.
///
/// Nothing is allocated on a header's word: the strategy counts are multiplied (with
/// overflow checks) and compared with the limits before any name or payoff is stored,
/// and names, payoffs and outcomes are stored only as they are read, so the memory used
/// is bounded by a multiple of the file's size (and the limits).
///
/// # Errors
///
/// [`Error::Nfg`] with the 1-based line and column of the first offending token for a
/// malformed file (a strategy count that is not plain decimal digits, an outcome with a
/// trailing comma, a payoff that is not a finite number or exceeds
/// [`MAX_PAYOFF_MAGNITUDE`]), [`Error::TooManyProfiles`] or [`Error::TooManyPayoffs`]
/// for a game over the limits.
///
/// # Complexity
///
/// Linear in the file size.
pub fn parse(text: &str, limits: &Limits) -> Result<NfgFile, Error> {
    let mut parser = Parser::new(text);
    let header = parse_header(&mut parser)?;
    let n = header.players.len();
    let actions: Vec<usize> = match &header.strategies {
        Strategies::Counts(c) => c.clone(),
        Strategies::Names(names) => names.iter().map(Vec::len).collect(),
    };
    let space = ProfileSpace::with_limit(&actions, limits.max_profiles)?;
    let len = space.len();
    let entries = len
        .checked_mul(n)
        .filter(|&e| e <= limits.max_payoffs)
        .ok_or(Error::TooManyPayoffs {
            limit: limits.max_payoffs,
        })?;
    let gambit = parse_payoffs(&mut parser, n, len, entries)?;
    if parser.peek()?.is_some() {
        return Err(parser.fail("expected end of file"));
    }
    let mut costs = vec![0.0; entries];
    for r in 0..len {
        let g = space.to_gambit_index(r);
        for i in 0..n {
            costs[i * len + r] = -gambit.payoff(g, i, n);
        }
    }
    drop(gambit);
    let game = DenseGame::from_player_costs(space, costs)?;
    // default names only now: the file has proved (by its payoffs) that it is this big
    let strategies = match header.strategies {
        Strategies::Names(names) => names,
        Strategies::Counts(counts) => counts
            .iter()
            .map(|&k| (1..=k).map(|s| s.to_string()).collect())
            .collect(),
    };
    Ok(NfgFile {
        title: header.title,
        comment: header.comment,
        players: header.players,
        strategies,
        game,
    })
}

/// A header's strategies: counts (payoff-list form) or names (outcome-list form).
enum Strategies {
    Counts(Vec<usize>),
    Names(Vec<Vec<String>>),
}

struct Header {
    title: String,
    comment: String,
    players: Vec<String>,
    strategies: Strategies,
}

fn parse_header(parser: &mut Parser<'_>) -> Result<Header, Error> {
    let (line, col) = parser.here()?;
    let magic = parser.word("'NFG'")?;
    if magic != "NFG" {
        return Err(err(line, col, format!("expected 'NFG', found '{magic}'")));
    }
    let (line, col) = parser.here()?;
    let version = parser.word("version 1")?;
    if version != "1" {
        return Err(err(
            line,
            col,
            format!("unsupported version '{version}', expected 1"),
        ));
    }
    let (line, col) = parser.here()?;
    let kind = parser.word("'R'")?;
    if kind != "R" && kind != "D" {
        return Err(err(line, col, format!("expected 'R', found '{kind}'")));
    }
    let title = parser.string("the title string")?;
    parser.expect(Tok::Open, "'{' before the player names")?;
    let players = parser.strings_to_close("a player name or '}'")?;
    if players.is_empty() {
        let (line, col) = parser.here()?;
        return Err(err(line, col, "the game has no players"));
    }
    parser.expect(Tok::Open, "'{' before the strategies")?;
    let named = parser.is(Tok::Open)?;
    let mut names: Vec<Vec<String>> = Vec::new();
    let mut counts: Vec<usize> = Vec::new();
    for player in 1..=players.len() {
        let (line, col) = parser.here()?;
        if named {
            parser.expect(Tok::Open, "'{' before a player's strategy names")?;
            let own = parser.strings_to_close("a strategy name or '}'")?;
            if own.is_empty() {
                return Err(err(line, col, format!("player {player} has no strategies")));
            }
            names.push(own);
        } else {
            let k = parser.count("a number of strategies")?;
            if k == 0 {
                return Err(err(line, col, format!("player {player} has no strategies")));
            }
            counts.push(k);
        }
    }
    parser.expect(Tok::Close, "'}' after the strategies")?;
    let comment = if parser.is_string()? {
        parser.string("a comment")?
    } else {
        String::new()
    };
    Ok(Header {
        title,
        comment,
        players,
        strategies: if named {
            Strategies::Names(names)
        } else {
            Strategies::Counts(counts)
        },
    })
}

/// The payoffs as read, in Gambit's profile order.
enum GambitPayoffs {
    /// `flat[g * n + i]` for Gambit profile index `g`.
    Flat(Vec<f64>),
    /// One outcome number per profile (0 = the null outcome), and the outcomes.
    Outcomes {
        of_profile: Vec<usize>,
        outcomes: Vec<Vec<f64>>,
    },
}

impl GambitPayoffs {
    fn payoff(&self, g: usize, i: usize, n: usize) -> f64 {
        match self {
            Self::Flat(flat) => flat[g * n + i],
            Self::Outcomes {
                of_profile,
                outcomes,
            } => match of_profile[g] {
                0 => 0.0,
                o => outcomes[o - 1][i],
            },
        }
    }
}

/// Reads the payoffs of `len` profiles of `n` players (`entries = len · n`), storing
/// each only once it is read.
fn parse_payoffs(
    parser: &mut Parser<'_>,
    n: usize,
    len: usize,
    entries: usize,
) -> Result<GambitPayoffs, Error> {
    if !parser.is(Tok::Open)? {
        let mut flat = Vec::new();
        while flat.len() < entries {
            flat.push(parser.number()?);
        }
        return Ok(GambitPayoffs::Flat(flat));
    }
    parser.next()?;
    let mut outcomes: Vec<Vec<f64>> = Vec::new();
    while parser.is(Tok::Open)? {
        parser.next()?;
        parser.string("an outcome name")?;
        let mut pay = Vec::new();
        while !parser.is(Tok::Close)? {
            if pay.len() == n {
                return Err(parser.fail(format!("expected '}}' after {n} payoffs")));
            }
            pay.push(parser.number()?);
            if parser.is(Tok::Comma)? {
                parser.next()?;
                if parser.is(Tok::Close)? {
                    return Err(parser.fail("expected a payoff after ','"));
                }
            }
        }
        if pay.len() != n {
            return Err(parser.fail(format!("expected {n} payoffs, got {}", pay.len())));
        }
        parser.next()?;
        outcomes.push(pay);
    }
    parser.expect(Tok::Close, "'{' starting an outcome or '}'")?;
    let mut of_profile = Vec::new();
    while of_profile.len() < len {
        let (line, col) = parser.here()?;
        let o = parser.count("an outcome number")?;
        if o > outcomes.len() {
            return Err(err(
                line,
                col,
                format!("outcome {o} does not exist (there are {})", outcomes.len()),
            ));
        }
        of_profile.push(o);
    }
    Ok(GambitPayoffs::Outcomes {
        of_profile,
        outcomes,
    })
}

fn quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for ch in s.chars() {
        if ch == '"' || ch == '\\' {
            out.push('\\');
        }
        out.push(ch);
    }
    out.push('"');
    out
}

/// Writes any game as an `.nfg` file in the chosen form, players named "1", "2", … and
/// strategies "1", "2", …; payoffs are the negated costs, printed in Rust's shortest
/// round-trip decimal form, so [`parse`] gives back the same costs bit for bit.
///
/// # Errors
///
/// [`Error::TooManyProfiles`] or [`Error::NonFiniteCost`].
///
/// # Complexity
///
/// O(P · n) for P profiles and n players.
pub fn write<G: Game + ?Sized>(
    game: &G,
    title: &str,
    form: NfgForm,
    limits: &Limits,
) -> Result<String, Error> {
    let space = game.profile_space(limits.max_profiles)?;
    let n = space.num_players();
    let tables: Vec<_> = (0..n)
        .map(|i| game.player_costs(i, &space))
        .collect::<Result<_, _>>()?;
    let names: Vec<String> = (1..=n).map(|i| quote(&i.to_string())).collect();
    let mut out = format!("NFG 1 R {} {{ {} }}\n\n", quote(title), names.join(" "));
    // row-major index of each Gambit-ordered profile
    let mut order = vec![0usize; space.len()];
    for (r, slot) in (0..space.len()).map(|r| (r, space.to_gambit_index(r))) {
        order[slot] = r;
    }
    let payoff = |i: usize, r: usize| -> f64 { -tables[i][r] };
    match form {
        NfgForm::Payoffs => {
            let counts: Vec<String> = space.actions().iter().map(ToString::to_string).collect();
            let _ = write!(out, "{{ {} }}\n\"\"\n\n", counts.join(" "));
            for &r in &order {
                for i in 0..n {
                    let _ = write!(out, "{} ", payoff(i, r));
                }
                out.push('\n');
            }
        }
        NfgForm::Outcomes => {
            out.push('{');
            for (i, &k) in space.actions().iter().enumerate() {
                let s: Vec<String> = (1..=k).map(|a| quote(&a.to_string())).collect();
                let _ = writeln!(
                    out,
                    "{}{{ {} }}",
                    if i == 0 { " " } else { "" },
                    s.join(" ")
                );
            }
            out.push_str("}\n\"\"\n\n{\n");
            for &r in &order {
                let pays: Vec<String> = (0..n).map(|i| payoff(i, r).to_string()).collect();
                let _ = writeln!(out, "{{ \"\" {} }}", pays.join(", "));
            }
            out.push_str("}\n");
            for o in 1..=space.len() {
                let _ = write!(out, "{o} ");
            }
            out.push('\n');
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_err(text: &str) -> (usize, usize, String) {
        match parse(text, &Limits::default()) {
            Err(Error::Nfg {
                line,
                column,
                message,
            }) => (line, column, message),
            other => panic!("expected an nfg error, got {other:?}"),
        }
    }

    #[test]
    fn numbers() {
        assert_eq!(parse_number("3/2"), Some(1.5));
        assert_eq!(parse_number("-7"), Some(-7.0));
        assert_eq!(parse_number("1.25e2"), Some(125.0));
        assert_eq!(parse_number("inf"), None);
        assert_eq!(parse_number("NaN"), None);
        assert_eq!(parse_number("1/0"), None);
        assert_eq!(parse_number("x"), None);
    }

    #[test]
    fn errors_have_positions() {
        let (l, c, _) = parse_err("NFG 2 R \"t\" { \"a\" } { 2 }\n1 2");
        assert_eq!((l, c), (1, 5));
        let (l, c, m) = parse_err("NFG 1 R \"t\" { \"a\" \"b\" } { 2 2 }\n\"\"\n1 2 3 4\n5 6 x 8");
        assert_eq!((l, c), (4, 5), "{m}");
        let (l, c, m) = parse_err("NFG 1 R \"t\" { \"a\" } { 2 }\n1");
        assert_eq!((l, c), (2, 2), "{m}");
        assert!(m.contains("end of file"));
        let (l, _, _) = parse_err("NFG 1 R \"t\" { \"a\" } { 0 }\n");
        assert_eq!(l, 1);
        let (_, _, m) = parse_err("NFG 1 R \"t\" { \"a\" } { 1 }\n\"\" 1 2");
        assert!(m.contains("end of file"), "{m}");
        let (l, c, m) = parse_err(
            "NFG 1 R \"t\" { \"a\" \"b\" }\n{ { \"x\" } { \"y\" } }\n\"\"\n{\n{ \"\" 1, 2 }\n}\n2\n",
        );
        assert_eq!((l, c), (7, 1), "{m}");
        let (l, c, _) = parse_err("NFG 1 R \"t { \"a\" }");
        assert_eq!((l, c), (1, 15));
        let (l, c, m) = parse_err("NFG 1 R \"t\" { \"a\" } { 1 }\n\"unterminated\n");
        assert_eq!((l, c), (2, 1));
        assert!(m.contains("unterminated"), "{m}");
        assert!(matches!(
            parse(
                "NFG 1 R \"t\" { \"a\" \"b\" } { 1000 1000 }",
                &Limits::default().with_max_profiles(10)
            ),
            Err(Error::TooManyProfiles { limit: 10 })
        ));
    }

    #[test]
    fn null_outcome_and_escapes() {
        let f = parse(
            "NFG 1 R \"a \\\"b\\\"\" { \"p\" \"q\" }\n{ { \"x\" \"y\" } { \"z\" } }\n\"c\"\n{\n{ \"o\" 3 4 }\n}\n0 1\n",
            &Limits::default(),
        )
        .unwrap();
        assert_eq!(f.title, "a \"b\"");
        assert_eq!(f.comment, "c");
        assert_eq!(
            f.strategies,
            vec![vec!["x".to_string(), "y".into()], vec!["z".into()]]
        );
        assert_eq!(f.game.cost(0, &[0, 0]), 0.0);
        assert_eq!(f.game.cost(1, &[1, 0]), -4.0);
    }
}
