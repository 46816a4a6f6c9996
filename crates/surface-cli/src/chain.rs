//! A library error and its sources as the one line the command prints.

use std::error::Error;

/// `error: source: source of the source …`, each message once.
///
/// The library's errors keep the cause out of their own message and return
/// it from [`Error::source`], so joining the chain repeats nothing.
pub(crate) fn one_line(e: &(dyn Error + 'static)) -> String {
    let mut line = e.to_string();
    let mut next = e.source();
    while let Some(source) = next {
        line.push_str(": ");
        line.push_str(&source.to_string());
        next = source.source();
    }
    line
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use surface::Surface;
    use surface::core::{Facet, StlFormat};
    use surface::glam::DVec3;

    use super::*;

    #[test]
    fn a_read_error_through_the_facade_is_file_what_and_os_reason() {
        let path = Path::new("/nonexistent-surface-dir/part.stl");
        let os = std::fs::File::open(path).unwrap_err().to_string();
        let err = Surface::load_from_file(path).unwrap_err();
        assert_eq!(one_line(&err), format!("{}: cannot read: {os}", path.display()));
    }

    #[test]
    fn a_write_error_through_the_facade_is_file_what_and_os_reason() {
        let path = Path::new("/nonexistent-surface-dir/out.stl");
        let os = std::fs::File::create(path).unwrap_err().to_string();
        let facet = Facet::new(DVec3::ZERO, DVec3::X, DVec3::Y);
        let triangle = Surface::from_facets(&[facet]).unwrap();
        let err = triangle.save_into_file(path, StlFormat::Binary).unwrap_err();
        assert_eq!(one_line(&err), format!("{}: cannot write: {os}", path.display()));
    }

    #[test]
    fn an_error_without_a_source_is_its_message() {
        let err = std::io::Error::other("plain");
        assert_eq!(one_line(&err), "plain");
    }
}
