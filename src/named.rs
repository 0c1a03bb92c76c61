//! Enums with names: the one list from which each named enum's
//! `as_str`, `Display`, `FromStr`, `ALL` and the error text that lists the
//! accepted names all come, so that they cannot drift apart.

/// "a", "a or b", "a, b or c".
pub(crate) fn one_of(names: &[&str]) -> String {
    match names {
        [] => String::new(),
        [one] => (*one).to_string(),
        [rest @ .., last] => format!("{} or {last}", rest.join(", ")),
    }
}

/// Declares an enum whose variants each have a name (used on the command
/// line and in files): `as_str`, `Display`, `FromStr` (an
/// [`crate::error::Error::Argument`] naming `$what` and listing every name),
/// `ALL` in declaration order, `named()` and `names()`.
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident ($what:literal) {
            $( $(#[$vmeta:meta])* $variant:ident = $text:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        $vis enum $name {
            $( $(#[$vmeta])* $variant ),+
        }

        impl $name {
            /// Every variant, in declaration order.
            pub const ALL: [$name; <[&str]>::len(&[$($text),+])] = [$($name::$variant),+];

            /// The name used on the command line and in files.
            pub fn as_str(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }

            /// The variant named `name`, if any: a name read back from a
            /// file, as a value to compare.
            pub fn named(name: &str) -> Option<Self> {
                Self::ALL.into_iter().find(|v| v.as_str() == name)
            }

            /// The accepted names, as errors list them ("a, b or c").
            pub fn names() -> String {
                crate::named::one_of(&[$($text),+])
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }

        impl std::str::FromStr for $name {
            type Err = crate::error::Error;
            fn from_str(s: &str) -> crate::error::Result<Self> {
                Self::named(s)
                    .ok_or_else(|| crate::error::Error::argument($what, s, Self::names()))
            }
        }
    };
}

pub(crate) use named_enum;

#[cfg(test)]
mod tests {
    use super::one_of;

    #[test]
    fn names_are_listed_as_prose() {
        assert_eq!(one_of(&["p"]), "p");
        assert_eq!(one_of(&["p", "pi"]), "p or pi");
        assert_eq!(one_of(&["a", "b", "c"]), "a, b or c");
    }
}
