//! raster-cpu
