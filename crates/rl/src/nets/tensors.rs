//! Moving data between host slices and Burn tensors.

use burn::tensor::{Device, Tensor, TensorData};

/// A `rows × cols` matrix on `device` from row-major host data (copied).
///
/// # Panics
/// If `data.len() != rows * cols`.
pub fn matrix(data: &[f32], rows: usize, cols: usize, device: &Device) -> Tensor<2> {
    assert_eq!(data.len(), rows * cols, "matrix data has the wrong length");
    Tensor::from_data(TensorData::new(data.to_vec(), [rows, cols]), device)
}

/// A column vector (`n × 1`) on `device`.
pub fn column(data: &[f32], device: &Device) -> Tensor<2> {
    matrix(data, data.len(), 1, device)
}

/// The values of a tensor, row-major, on the host.
#[cfg(test)]
pub fn to_vec<const D: usize>(tensor: Tensor<D>) -> Vec<f32> {
    tensor
        .into_data()
        .try_into_vec_as::<f32>()
        .expect("an f32 tensor converts to f32 values")
}

/// Copies a tensor's values into `out` (which must have exactly as many).
pub fn write_into<const D: usize>(tensor: Tensor<D>, out: &mut [f32]) {
    let data = tensor.into_data();
    let values = data
        .as_slice::<f32>()
        .expect("an f32 tensor has f32 values");
    out.copy_from_slice(values);
}
