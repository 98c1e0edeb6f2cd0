//! modelDescription.xml for FMI 3.0 (placeholder: being written).
