//! The files an instance reads: the .fmu's resources folder as the host names it at
//! instantiation (FMI 2.0: `fmuResourceLocation`, a `file:` URI with its path
//! percent-encoded; FMI 3.0: `resourcePath`, a native path), and the maps that the String
//! parameters `assist.boostTable` and `sbw.ratioTable` name (absolute, or relative to that
//! folder), read when the parameter is set and handed to the core's parser: one path
//! ([`TableFile`]) for both. A file that cannot be a map is refused when
//! initialisation ends, with the file, the row and the column named.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::model::steer_by_wire::RatioMap;
use crate::model::{BoostMap, MapError};

/// The instance's resources folder, or why there is none to find relative files in.
#[derive(Debug, Clone, PartialEq)]
pub struct ResourceFolder(Result<PathBuf, String>);

impl ResourceFolder {
    /// FMI 2.0's `fmuResourceLocation`: a `file:` URI (RFC 8089), its path percent-encoded.
    pub fn from_uri(uri: Option<&str>) -> Self {
        ResourceFolder(match uri {
            None => Err("fmi2Instantiate was given no fmuResourceLocation (NULL, or not UTF-8)".into()),
            Some(uri) => uri_path(uri, cfg!(windows))
                .and_then(native_path)
                .map_err(|why| format!("fmi2Instantiate's fmuResourceLocation \"{uri}\" is refused: {why}")),
        })
    }

    /// No folder: for a model that reads no files.
    pub fn none(model: &str) -> Self {
        ResourceFolder(Err(format!("{model} reads no files")))
    }

    /// FMI 3.0's `resourcePath`: a native path (None: the host gave none).
    pub fn from_path(path: Option<PathBuf>) -> Self {
        ResourceFolder(path.ok_or_else(|| "the instantiation was given no resourcePath".into()))
    }

    /// The file `name` names: itself when absolute, else in the resources folder.
    pub fn resolve(&self, name: &str) -> Result<PathBuf, String> {
        let path = Path::new(name);
        if path.is_absolute() {
            return Ok(path.to_path_buf());
        }
        match &self.0 {
            Ok(folder) => Ok(folder.join(path)),
            Err(why) => Err(format!("it is relative to the resources folder, which is unknown: {why}")),
        }
    }
}

/// The path of a `file:` URI, percent-decoded, as a platform writes it (`windows`: a drive
/// letter without the URI's leading slash, a host other than localhost as a UNC share). A
/// `%` not followed by two hex digits is kept as it is: some hosts do not encode at all.
fn uri_path(uri: &str, windows: bool) -> Result<Vec<u8>, String> {
    let scheme = uri.get(..5).filter(|s| s.eq_ignore_ascii_case("file:")).ok_or("it is not a file: URI")?;
    let rest = &uri[scheme.len()..];
    let path = match rest.strip_prefix("//") {
        None => rest.to_string(),
        Some(after) => {
            let (host, path) = after.split_at(after.find('/').unwrap_or(after.len()));
            match host {
                "" => path.to_string(),
                h if h.eq_ignore_ascii_case("localhost") => path.to_string(),
                _ if windows => format!("//{host}{path}"),
                _ => return Err(format!("its host \"{host}\" is not this machine")),
            }
        }
    };
    let mut bytes = percent_decoded(&path);
    let drive = |b: &[u8]| b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':';
    if windows && drive(&bytes) {
        bytes.remove(0);
    }
    Ok(bytes)
}

/// `text` with every `%XX` (two hex digits) replaced by its byte.
fn percent_decoded(text: &str) -> Vec<u8> {
    let bytes = text.as_bytes();
    let hex = |b: u8| (b as char).to_digit(16).map(|d| d as u8);
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match (bytes[i], bytes.get(i + 1).copied().and_then(hex), bytes.get(i + 2).copied().and_then(hex)) {
            (b'%', Some(high), Some(low)) => {
                out.push(high * 16 + low);
                i += 3;
            }
            (b, _, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    out
}

/// The decoded bytes of a path as a path of this platform (any bytes on Unix, UTF-8 elsewhere).
fn native_path(bytes: Vec<u8>) -> Result<PathBuf, String> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStringExt;
        Ok(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
    }
    #[cfg(not(unix))]
    {
        String::from_utf8(bytes).map(PathBuf::from).map_err(|_| "its decoded path is not UTF-8".to_string())
    }
}

/// A map that a String parameter names by its file (DESIGN.md 9 and 11): the parameter's
/// name, and the core's parser and writer of the CSV text.
pub trait TableMap: Sized + Clone + PartialEq + std::fmt::Debug {
    /// The String parameter that names the file (`assist.boostTable`, `sbw.ratioTable`).
    const VARIABLE: &'static str;
    /// The map the CSV text describes, or why it is none, naming the row and the column.
    fn parse_csv(text: &str) -> Result<Self, MapError>;
    /// The map as a CSV text that [`Self::parse_csv`] reads back bit for bit.
    fn to_csv_text(&self) -> String;
}

impl TableMap for BoostMap {
    const VARIABLE: &'static str = "assist.boostTable";
    fn parse_csv(text: &str) -> Result<Self, MapError> {
        BoostMap::parse(text)
    }
    fn to_csv_text(&self) -> String {
        self.to_csv()
    }
}

impl TableMap for RatioMap {
    const VARIABLE: &'static str = "sbw.ratioTable";
    fn parse_csv(text: &str) -> Result<Self, MapError> {
        RatioMap::parse(text)
    }
    fn to_csv_text(&self) -> String {
        self.to_csv()
    }
}

/// A String parameter that names a table file, as set: its text, and the map its file
/// holds (None for ""), or why the file cannot be one.
#[derive(Debug, Clone, PartialEq)]
pub struct TableFile<M> {
    pub text: String,
    pub map: Result<Option<Arc<M>>, String>,
}

/// `assist.boostTable` (DESIGN.md 9).
pub type BoostTable = TableFile<BoostMap>;
/// `sbw.ratioTable`, law 3's map (DESIGN.md 11).
pub type RatioTable = TableFile<RatioMap>;

impl<M> Default for TableFile<M> {
    /// The start value: "", no map.
    fn default() -> Self {
        TableFile { text: String::new(), map: Ok(None) }
    }
}

impl<M: TableMap> TableFile<M> {
    /// The table `text` names, read now: "" is none (the law), anything else a file.
    pub fn load(text: &str, resources: &ResourceFolder) -> Self {
        let map = if text.is_empty() { Ok(None) } else { read::<M>(text, resources).map(|map| Some(Arc::new(map))) };
        TableFile { text: text.to_string(), map }
    }

    /// The map to build the system with, or (the file cannot be one) why, naming the file,
    /// the row and the column.
    pub fn map(&self) -> Result<Option<Arc<M>>, String> {
        self.map.clone()
    }

    /// The map if the file is one; None also when it is not (for checks that need no map).
    pub fn loaded(&self) -> Option<Arc<M>> {
        self.map.clone().ok().flatten()
    }
}

/// The map in the file `name` names.
fn read<M: TableMap>(name: &str, resources: &ResourceFolder) -> Result<M, String> {
    let refused = |why: String| format!("{} = \"{name}\" is refused: {why}", M::VARIABLE);
    let path = resources.resolve(name).map_err(refused)?;
    let text = std::fs::read_to_string(&path).map_err(|e| refused(format!("the file {} cannot be read: {e}", path.display())))?;
    M::parse_csv(&text).map_err(|e| refused(format!("the file {}, {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decoded(uri: &str, windows: bool) -> Result<String, String> {
        uri_path(uri, windows).map(|b| String::from_utf8(b).unwrap())
    }

    #[test]
    fn file_uris_are_percent_decoded() {
        let linux = |uri| decoded(uri, false);
        assert_eq!(linux("file:///tmp/fmu/resources"), Ok("/tmp/fmu/resources".into()));
        assert_eq!(linux("file:/tmp/fmu/resources/"), Ok("/tmp/fmu/resources/".into()), "the short form");
        assert_eq!(linux("file://localhost/tmp/x"), Ok("/tmp/x".into()));
        assert_eq!(linux("FILE:///tmp/x"), Ok("/tmp/x".into()), "the scheme in any case");
        assert_eq!(linux("file:///tmp/my%20dir/100%25/r%C3%A9sum%C3%A9%23/resources"), Ok("/tmp/my dir/100%/résumé#/resources".into()));
        assert_eq!(linux("file:///tmp/%2f%2F"), Ok("/tmp///".into()), "hex digits in either case");
        assert_eq!(linux("file:///tmp/50%/a%2"), Ok("/tmp/50%/a%2".into()), "a bare % is kept, as a host that does not encode means it");
        assert_eq!(linux("file:///tmp/a b"), Ok("/tmp/a b".into()));
        assert!(linux("http://host/resources").unwrap_err().contains("not a file: URI"));
        assert!(linux("file://server/share/resources").unwrap_err().contains("\"server\" is not this machine"));
        assert!(linux("").is_err() && linux("fil").is_err());
    }

    #[test]
    fn windows_uris_lose_the_slash_before_the_drive_and_keep_shares() {
        let windows = |uri| decoded(uri, true);
        assert_eq!(windows("file:///C:/Users/A%20B/fmu/resources"), Ok("C:/Users/A B/fmu/resources".into()));
        assert_eq!(windows("file:/d:/x"), Ok("d:/x".into()));
        assert_eq!(windows("file://server/share/resources"), Ok("//server/share/resources".into()));
    }

    #[cfg(unix)]
    #[test]
    fn a_decoded_path_may_be_any_bytes_on_unix() {
        use std::os::unix::ffi::OsStrExt;
        let folder = ResourceFolder::from_uri(Some("file:///tmp/%FF/resources"));
        let file = folder.resolve("boost/a.csv").unwrap();
        assert_eq!(file.as_os_str().as_bytes(), b"/tmp/\xff/resources/boost/a.csv");
    }

    #[test]
    fn relative_names_are_found_in_the_resources_folder_and_absolute_ones_anywhere() {
        let folder = ResourceFolder::from_uri(Some("file:///tmp/fmu%201/resources"));
        assert_eq!(folder.resolve("boost/column-eps.csv"), Ok(PathBuf::from("/tmp/fmu 1/resources/boost/column-eps.csv")));
        assert_eq!(folder.resolve("/srv/maps/a.csv"), Ok(PathBuf::from("/srv/maps/a.csv")));
        let none = ResourceFolder::from_uri(None);
        assert!(none.resolve("boost/a.csv").unwrap_err().contains("no fmuResourceLocation"));
        assert_eq!(none.resolve("/srv/a.csv"), Ok(PathBuf::from("/srv/a.csv")));
        let bad = ResourceFolder::from_uri(Some("ftp://x/resources"));
        assert!(bad.resolve("a.csv").unwrap_err().contains("\"ftp://x/resources\" is refused: it is not a file: URI"));
        assert_eq!(ResourceFolder::from_path(Some("/opt/fmu/resources/".into())).resolve("b.csv"), Ok(PathBuf::from("/opt/fmu/resources/b.csv")));
        assert!(ResourceFolder::from_path(None).resolve("b.csv").unwrap_err().contains("no resourcePath"));
    }

    #[test]
    fn a_table_is_read_when_set_and_its_faults_name_the_file() {
        let dir = std::env::temp_dir().join(format!("steering-boost-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("boost")).unwrap();
        std::fs::write(dir.join("boost/good.csv"), "v,0,10\n0,0,0\n5,10,5\n").unwrap();
        std::fs::write(dir.join("boost/bad.csv"), "v,0,10\n0,0,0\n5,10,five\n").unwrap();
        let folder = ResourceFolder::from_path(Some(dir.clone()));
        assert_eq!(BoostTable::load("", &folder), BoostTable::default());
        let good = BoostTable::load("boost/good.csv", &folder);
        assert_eq!(good.loaded().unwrap().cell(1, 1), 5.0);
        let bad = BoostTable::load("boost/bad.csv", &folder).map().unwrap_err();
        let file = dir.join("boost/bad.csv");
        assert_eq!(
            bad,
            format!("assist.boostTable = \"boost/bad.csv\" is refused: the file {}, row 3, column 3: the assist torque \"five\" is not a number", file.display())
        );
        let missing = BoostTable::load("boost/none.csv", &folder);
        assert!(missing.loaded().is_none());
        assert!(missing.map().unwrap_err().contains(&format!("the file {} cannot be read", dir.join("boost/none.csv").display())));
        std::fs::remove_dir_all(dir).unwrap();
    }
}
