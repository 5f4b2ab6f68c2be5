//! [`Src`]: a slice of [`Ch`] as nom input, so the lexer's combinators read the text
//! with its origins and no copy into a `String`. Items are the characters; positions
//! are indices into the slice (a word's span then comes from its characters' origins).

use super::Ch;
use nom::{Compare, CompareResult, FindSubstring, Input, Needed};

#[derive(Clone, Copy, Debug)]
pub struct Src<'a>(pub &'a [Ch]);

impl<'a> Src<'a> {
    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    fn starts_with(&self, s: &str) -> bool {
        let mut it = self.0.iter();
        s.chars().all(|c| it.next().is_some_and(|ch| ch.c == c))
    }
}

pub type Chars<'a> = std::iter::Map<std::slice::Iter<'a, Ch>, fn(&Ch) -> char>;

fn ch(c: &Ch) -> char {
    c.c
}

impl<'a> Input for Src<'a> {
    type Item = char;
    type Iter = Chars<'a>;
    type IterIndices = std::iter::Enumerate<Chars<'a>>;

    fn input_len(&self) -> usize {
        self.0.len()
    }

    fn take(&self, index: usize) -> Self {
        Src(&self.0[..index])
    }

    fn take_from(&self, index: usize) -> Self {
        Src(&self.0[index..])
    }

    fn take_split(&self, index: usize) -> (Self, Self) {
        let (prefix, suffix) = self.0.split_at(index);
        (Src(suffix), Src(prefix))
    }

    fn position<P>(&self, predicate: P) -> Option<usize>
    where
        P: Fn(Self::Item) -> bool,
    {
        self.0.iter().position(|c| predicate(c.c))
    }

    fn iter_elements(&self) -> Self::Iter {
        self.0.iter().map(ch as fn(&Ch) -> char)
    }

    fn iter_indices(&self) -> Self::IterIndices {
        self.iter_elements().enumerate()
    }

    fn slice_index(&self, count: usize) -> Result<usize, Needed> {
        if count <= self.0.len() {
            Ok(count)
        } else {
            Err(Needed::new(count - self.0.len()))
        }
    }
}

impl Compare<&str> for Src<'_> {
    fn compare(&self, t: &str) -> CompareResult {
        if self.starts_with(t) {
            CompareResult::Ok
        } else if self.0.len() < t.chars().count()
            && t.chars().zip(self.0.iter()).all(|(a, b)| a == b.c)
        {
            CompareResult::Incomplete
        } else {
            CompareResult::Error
        }
    }

    fn compare_no_case(&self, t: &str) -> CompareResult {
        let mut it = self.0.iter();
        let same = t.chars().all(|c| {
            it.next()
                .is_some_and(|ch| ch.c.to_lowercase().eq(c.to_lowercase()))
        });
        if same {
            CompareResult::Ok
        } else {
            CompareResult::Error
        }
    }
}

impl FindSubstring<&str> for Src<'_> {
    fn find_substring(&self, substr: &str) -> Option<usize> {
        let Some(first) = substr.chars().next() else {
            return Some(0);
        };
        let n = substr.chars().count();
        let mut i = 0;
        while i + n <= self.0.len() {
            let rest = &self.0[i..];
            // Jump to the next occurrence of the first character.
            let k = rest.iter().position(|c| c.c == first)?;
            i += k;
            if Src(&self.0[i..]).starts_with(substr) {
                return Some(i);
            }
            i += 1;
        }
        None
    }
}
