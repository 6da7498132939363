//! A thin layer over quick-xml: elements from `(name, value)` attribute lists, errors as
//! [`Error`]. Attribute values are escaped by quick-xml.

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};

use crate::error::Error;

/// Attributes in the order written (we follow the XSD's declaration order).
pub type Attrs = Vec<(&'static str, String)>;

pub struct Xml(Writer<Vec<u8>>);

impl Xml {
    /// A document with the `<?xml version="1.0" encoding="UTF-8"?>` declaration written.
    pub fn new() -> Result<Xml, Error> {
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        Ok(Xml(w))
    }

    pub fn start(&mut self, name: &str, attrs: &Attrs) -> Result<(), Error> {
        Ok(self.0.write_event(Event::Start(element(name, attrs)))?)
    }

    pub fn empty(&mut self, name: &str, attrs: &Attrs) -> Result<(), Error> {
        Ok(self.0.write_event(Event::Empty(element(name, attrs)))?)
    }

    pub fn end(&mut self, name: &str) -> Result<(), Error> {
        Ok(self.0.write_event(Event::End(BytesEnd::new(name)))?)
    }

    /// The document as text, ending in a newline.
    pub fn finish(self) -> Result<String, Error> {
        let mut text = String::from_utf8(self.0.into_inner())
            .map_err(|e| Error::Write(std::io::Error::other(e)))?;
        text.push('\n');
        Ok(text)
    }
}

fn element<'a>(name: &'a str, attrs: &'a Attrs) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for (key, value) in attrs {
        e.push_attribute((*key, value.as_str()));
    }
    e
}
