//! Fixed-length arrays that refuse extra elements. serde's `[T; N]` reads the first N elements
//! of a TOML array and, through the TOML deserializer, silently drops the rest (only inside a
//! tagged table, buffered by serde, is the length checked), so `cells = [32, 128, 999]` passed.
//! Fields use `#[serde(deserialize_with = "exact_array::array")]` (or `arrays` for a list of
//! pairs) to get "expected an array of length 2, found 3 elements" instead.

use serde::de::{Deserializer, Error, IgnoredAny, SeqAccess, Visitor};
use serde::Deserialize;
use std::fmt;
use std::marker::PhantomData;

/// An array of exactly N elements.
pub struct Exact<T, const N: usize>(pub [T; N]);

struct ExactVisitor<T, const N: usize>(PhantomData<T>);

impl<'de, T: Deserialize<'de>, const N: usize> Visitor<'de> for ExactVisitor<T, N> {
    type Value = Exact<T, N>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "an array of length {N}")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut items = Vec::with_capacity(N);
        while items.len() < N {
            match seq.next_element::<T>()? {
                Some(v) => items.push(v),
                None => return Err(A::Error::invalid_length(items.len(), &self)),
            }
        }
        // Count, without reading them as T, whatever follows: the error is the length.
        let mut n = N;
        while seq.next_element::<IgnoredAny>()?.is_some() {
            n += 1;
        }
        if n > N {
            return Err(A::Error::invalid_length(n, &self));
        }
        let items: [T; N] = items
            .try_into()
            .map_err(|_| A::Error::invalid_length(N, &self))?;
        Ok(Exact(items))
    }
}

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for Exact<T, N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(ExactVisitor(PhantomData))
    }
}

/// `[T; N]`, refusing any other length.
pub fn array<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    Exact::deserialize(d).map(|e| e.0)
}

/// An optional list of `[T; N]`, each refusing any other length.
pub fn arrays<'de, D, T, const N: usize>(d: D) -> Result<Option<Vec<[T; N]>>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    let v: Option<Vec<Exact<T, N>>> = Option::deserialize(d)?;
    Ok(v.map(|v| v.into_iter().map(|e| e.0).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize, Debug)]
    struct Pair {
        #[serde(deserialize_with = "array")]
        x: [f64; 2],
        #[serde(default, deserialize_with = "arrays")]
        table: Option<Vec<[f64; 2]>>,
    }

    #[test]
    fn extra_and_missing_elements_are_refused() {
        let ok: Pair = toml::from_str("x = [1.0, 2.0]\ntable = [[0.0, 1.0]]").unwrap();
        assert_eq!(ok.x, [1.0, 2.0]);
        assert_eq!(ok.table, Some(vec![[0.0, 1.0]]));
        for (text, found) in [
            (
                "x = [1.0, 2.0, \"junk\"]",
                "invalid length 3, expected an array of length 2",
            ),
            (
                "x = [1.0]",
                "invalid length 1, expected an array of length 2",
            ),
            (
                "x = [1.0, 2.0]\ntable = [[0.0, 1.0, 9.0]]",
                "invalid length 3, expected an array of length 2",
            ),
            ("x = \"a\"", "expected an array of length 2"),
        ] {
            let e = toml::from_str::<Pair>(text).unwrap_err().to_string();
            assert!(e.contains(found), "{text}: {e}");
        }
    }
}
