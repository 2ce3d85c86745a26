//! Experience: the struct-of-arrays [`replay`] buffer of N interleaved environments and the
//! [`her`] sampler that relabels goals at sample time (a sampling plug-in: the buffer does not
//! know it).

pub(crate) mod her;
pub(crate) mod replay;
