//! The fault table (see the module docs of [`super`]).
