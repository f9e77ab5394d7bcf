//! Importing a PyTorch `state_dict` of vit-pytorch's `vit_for_small_dataset.ViT`.

use crate::arch::VitArchitecture;
use crate::error::VitError;
use crate::model::Vit;
use burn::module::Param;
use burn::nn::{LayerNorm, Linear};
use burn::tensor::{Device, Tensor, TensorData};
use gentlegrip_burn::burn;
use std::collections::BTreeMap;

/// One tensor of a PyTorch `state_dict`: its shape and its values, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct TorchTensor {
    /// PyTorch's shape (`[]` for a scalar).
    pub shape: Vec<usize>,
    /// The values, row-major.
    pub values: Vec<f32>,
}

/// The state_dict being read, and where from (for messages).
struct State<'a> {
    tensors: &'a BTreeMap<String, TorchTensor>,
    origin: &'a str,
    device: &'a Device,
}

impl State<'_> {
    fn get(&self, name: &str, shape: &[usize]) -> Result<&TorchTensor, VitError> {
        let error = |why: String| VitError::Weights {
            origin: self.origin.to_string(),
            tensor: name.to_string(),
            why,
        };
        let t = self
            .tensors
            .get(name)
            .ok_or_else(|| error("missing".into()))?;
        if t.shape != shape {
            return Err(error(format!(
                "shape {:?}, the model needs {shape:?}",
                t.shape
            )));
        }
        if t.values.len() != shape.iter().product::<usize>() {
            return Err(error(format!(
                "{} values for shape {shape:?}",
                t.values.len()
            )));
        }
        if t.values.iter().any(|v| !v.is_finite()) {
            return Err(error("holds a NaN or infinite value".into()));
        }
        Ok(t)
    }

    fn tensor<const D: usize>(&self, name: &str, shape: [usize; D]) -> Result<Tensor<D>, VitError> {
        let t = self.get(name, &shape)?;
        Ok(Tensor::from_data(
            TensorData::new(t.values.clone(), shape),
            self.device,
        ))
    }

    /// A Linear from PyTorch's [out, in] weight (burn's is [in, out]).
    fn linear(
        &self,
        prefix: &str,
        inputs: usize,
        outputs: usize,
        bias: bool,
    ) -> Result<Linear, VitError> {
        let weight = self
            .tensor(&format!("{prefix}.weight"), [outputs, inputs])?
            .transpose();
        let bias = if bias {
            Some(Param::from_tensor(
                self.tensor(&format!("{prefix}.bias"), [outputs])?,
            ))
        } else {
            None
        };
        Ok(Linear {
            weight: Param::from_tensor(weight),
            bias,
        })
    }

    fn layer_norm(&self, prefix: &str, width: usize, into: &mut LayerNorm) -> Result<(), VitError> {
        into.gamma = Param::from_tensor(self.tensor(&format!("{prefix}.weight"), [width])?);
        into.beta = Some(Param::from_tensor(
            self.tensor(&format!("{prefix}.bias"), [width])?,
        ));
        Ok(())
    }
}

impl Vit {
    /// The network of `arch` with the weights of a vit-pytorch
    /// `vit_for_small_dataset.ViT` `state_dict` (names as PyTorch writes
    /// them); `origin` names the source in errors. A missing, misshapen or
    /// non-finite tensor is a [`VitError::Weights`].
    pub fn from_torch_state(
        arch: &VitArchitecture,
        tensors: &BTreeMap<String, TorchTensor>,
        origin: &str,
        device: &Device,
    ) -> Result<Self, VitError> {
        let mut vit = Vit::new(arch, device)?;
        let s = State {
            tensors,
            origin,
            device,
        };
        let (dim, inner) = (arch.dim, arch.inner_dim());
        let patch = arch.patch_values();
        vit.positions = Param::from_tensor(s.tensor("pos_embedding", [1, arch.tokens(), dim])?);
        vit.cls_token = Param::from_tensor(s.tensor("cls_token", [1, 1, dim])?);
        s.layer_norm(
            "to_patch_embedding.to_patch_tokens.1",
            patch,
            &mut vit.patch_norm,
        )?;
        vit.patch_embed = s.linear("to_patch_embedding.to_patch_tokens.2", patch, dim, true)?;
        for (i, block) in vit.blocks.iter_mut().enumerate() {
            let at = |rest: &str| format!("transformer.layers.{i}.{rest}");
            let t = s.get(&at("0.temperature"), &[])?;
            block.temperature = Param::from_tensor(Tensor::from_data(
                TensorData::new(t.values.clone(), [1]),
                device,
            ));
            s.layer_norm(&at("0.norm"), dim, &mut block.attn_norm)?;
            block.qkv = s.linear(&at("0.to_qkv"), dim, 3 * inner, false)?;
            block.attn_out = s.linear(&at("0.to_out.0"), inner, dim, true)?;
            s.layer_norm(&at("1.net.0"), dim, &mut block.ff_norm)?;
            block.ff1 = s.linear(&at("1.net.1"), dim, arch.mlp_dim, true)?;
            block.ff2 = s.linear(&at("1.net.4"), arch.mlp_dim, dim, true)?;
        }
        s.layer_norm("mlp_head.0", dim, &mut vit.head_norm)?;
        vit.head = s.linear("mlp_head.1", dim, arch.classes, true)?;
        Ok(vit)
    }
}
