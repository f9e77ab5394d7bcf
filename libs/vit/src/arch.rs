//! The ViT's sizes: the paper's by default.

use serde::{Deserialize, Serialize};

/// The sizes of a [`crate::Vit`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VitArchitecture {
    /// Input side, px (square RGB images; default 224).
    pub image_size: usize,
    /// Patch side, px (default 32: 7 × 7 = 49 tokens).
    pub patch_size: usize,
    /// Input channels (default 3, RGB).
    pub channels: usize,
    /// Model width (default 128).
    pub dim: usize,
    /// Transformer blocks (default 6).
    pub depth: usize,
    /// Attention heads (default 16).
    pub heads: usize,
    /// Width of one head (default 64).
    pub dim_head: usize,
    /// Hidden width of each block's MLP (default 2048, the authors' code).
    pub mlp_dim: usize,
    /// Classes (default 2: hard, deformable).
    pub classes: usize,
    /// Dropout of attention, MLP and embeddings while training (default 0.1).
    pub dropout: f64,
}

impl Default for VitArchitecture {
    fn default() -> Self {
        VitArchitecture {
            image_size: 224,
            patch_size: 32,
            channels: 3,
            dim: 128,
            depth: 6,
            heads: 16,
            dim_head: 64,
            mlp_dim: 2048,
            classes: 2,
            dropout: 0.1,
        }
    }
}

impl VitArchitecture {
    /// Patches per image side.
    pub fn patches_per_side(&self) -> usize {
        self.image_size / self.patch_size.max(1)
    }

    /// Tokens per image: patches plus the class token.
    pub fn tokens(&self) -> usize {
        self.patches_per_side() * self.patches_per_side() + 1
    }

    /// Values of one shifted patch: p² × 5 × channels.
    pub fn patch_values(&self) -> usize {
        self.patch_size * self.patch_size * 5 * self.channels
    }

    /// Width of the heads together.
    pub fn inner_dim(&self) -> usize {
        self.heads * self.dim_head
    }

    /// Why these sizes make no network, if they do not.
    pub fn problem(&self) -> Option<String> {
        let sizes = [
            ("image_size", self.image_size),
            ("patch_size", self.patch_size),
            ("channels", self.channels),
            ("dim", self.dim),
            ("depth", self.depth),
            ("heads", self.heads),
            ("dim_head", self.dim_head),
            ("mlp_dim", self.mlp_dim),
            ("classes", self.classes),
        ];
        if let Some((name, _)) = sizes.iter().find(|(_, v)| *v == 0 || *v > 1 << 16) {
            return Some(format!("{name} must be in 1..=65536"));
        }
        if !self.image_size.is_multiple_of(self.patch_size) {
            return Some(format!(
                "image_size {} is not a multiple of patch_size {}",
                self.image_size, self.patch_size
            ));
        }
        if self.classes < 2 {
            return Some("a classifier needs at least 2 classes".into());
        }
        if !(0.0..1.0).contains(&self.dropout) {
            return Some(format!("dropout {} is outside [0, 1)", self.dropout));
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_sizes_make_49_patches_and_bad_sizes_are_named() {
        let a = VitArchitecture::default();
        assert_eq!(a.problem(), None);
        assert_eq!(a.tokens(), 50);
        assert_eq!(a.patch_values(), 32 * 32 * 15);
        let odd = VitArchitecture {
            patch_size: 30,
            ..a
        };
        assert!(odd.problem().unwrap().contains("multiple"));
        let none = VitArchitecture { heads: 0, ..a };
        assert!(none.problem().unwrap().contains("heads"));
        let one = VitArchitecture { classes: 1, ..a };
        assert!(one.problem().is_some());
    }
}
