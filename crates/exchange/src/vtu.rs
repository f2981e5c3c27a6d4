//! Point clouds as VTK XML UnstructuredGrid files (`.vtu`) with one VERTEX cell per particle.
//!
//! Both `rcsph-prep` (the particle model) and `rcsph-post` (frames, crack maps) write through
//! this one module. Compression is zlib or none: meshio cannot read LZ4, and vtkio 0.6 wrote
//! compressed files no reader opens, hence the pinned 0.7.0-rc2.

use std::path::Path;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataArray, DataSet, ElementType, IOBuffer, UnstructuredGridPiece,
    Version, VertexNumbers, Vtk,
};
use vtkio::xml::Compressor;

/// How the data arrays are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compression {
    None,
    /// zlib at the given level (1 fastest .. 9 smallest).
    Zlib(u32),
}

/// Named per-point arrays, added in order, then written in one go.
pub struct PointCloud {
    points: Vec<f64>,
    arrays: Vec<Attribute>,
    n: usize,
}

impl PointCloud {
    pub fn new(positions: &[[f64; 3]]) -> Self {
        Self { points: positions.iter().flatten().copied().collect(), arrays: Vec::new(), n: positions.len() }
    }
    pub fn len(&self) -> usize {
        self.n
    }
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
    fn check(&self, name: &str, len: usize, comps: usize) {
        assert_eq!(len, self.n * comps, "array {name}: {len} values for {} points x {comps}", self.n);
    }
    pub fn scalars(&mut self, name: &str, v: Vec<f64>) -> &mut Self {
        self.check(name, v.len(), 1);
        self.arrays.push(Attribute::DataArray(DataArray {
            name: name.into(),
            elem: ElementType::Scalars { num_comp: 1, lookup_table: None },
            data: IOBuffer::F64(v),
        }));
        self
    }
    pub fn ints(&mut self, name: &str, v: Vec<i32>) -> &mut Self {
        self.check(name, v.len(), 1);
        self.arrays.push(Attribute::DataArray(DataArray {
            name: name.into(),
            elem: ElementType::Scalars { num_comp: 1, lookup_table: None },
            data: IOBuffer::I32(v),
        }));
        self
    }
    pub fn vectors(&mut self, name: &str, v: &[[f64; 3]]) -> &mut Self {
        self.check(name, v.len(), 1);
        self.arrays.push(Attribute::DataArray(DataArray {
            name: name.into(),
            elem: ElementType::Vectors,
            data: IOBuffer::F64(v.iter().flatten().copied().collect()),
        }));
        self
    }
    /// A symmetric tensor `[xx, yy, zz, xy, yz, zx]` written as the full 9 components, row major.
    pub fn tensors(&mut self, name: &str, v: &[crate::tensor::Sym6]) -> &mut Self {
        self.check(name, v.len(), 1);
        let data = v.iter().flat_map(|t| [t[0], t[3], t[5], t[3], t[1], t[4], t[5], t[4], t[2]]).collect();
        self.arrays.push(Attribute::DataArray(DataArray { name: name.into(), elem: ElementType::Tensors, data: IOBuffer::F64(data) }));
        self
    }

    /// Writes the file atomically.
    pub fn write(self, path: &Path, compression: Compression) -> Result<(), String> {
        let n = self.n as u64;
        let piece = UnstructuredGridPiece {
            points: IOBuffer::F64(self.points),
            cells: Cells {
                cell_verts: VertexNumbers::XML { connectivity: (0..n).collect(), offsets: (1..=n).collect() },
                types: vec![CellType::Vertex; self.n],
            },
            data: Attributes { point: self.arrays, cell: Vec::new() },
        };
        let vtk = Vtk {
            version: Version::new(),
            title: String::new(),
            byte_order: ByteOrder::LittleEndian,
            file_path: None,
            data: DataSet::inline(piece),
        };
        let (comp, level) = match compression {
            Compression::None => (Compressor::None, 0),
            Compression::Zlib(l) => (Compressor::ZLib, l.clamp(1, 9)),
        };
        let xml = vtk.try_into_xml_format(comp, level).map_err(|e| format!("{}: cannot build VTU: {e}", path.display()))?;
        let text = xml.to_string();
        crate::codec::write_atomic(path, text.as_bytes()).map_err(|e| format!("{}: cannot write: {e}", path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_back_through_vtkio() {
        let dir = tempfile::tempdir().unwrap();
        for (name, comp) in [("a.vtu", Compression::None), ("b.vtu", Compression::Zlib(6))] {
            let p = dir.path().join(name);
            let pos = vec![[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [0.5, -1.0, 2.0]];
            let mut pc = PointCloud::new(&pos);
            pc.scalars("mass", vec![1.0, 2.0, 3.5]).ints("tag", vec![0, 1, 2]);
            pc.tensors("stress", &[[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]; 3]);
            pc.write(&p, comp).unwrap();
            let back = Vtk::import(&p).unwrap();
            let DataSet::UnstructuredGrid { pieces, .. } = back.data else { panic!("not a grid") };
            let piece = pieces[0].load_piece_data(None).unwrap();
            assert_eq!(piece.num_points(), 3);
            let names: Vec<String> = piece.data.point.iter().map(|a| a.name().to_string()).collect();
            assert_eq!(names, ["mass", "tag", "stress"]);
        }
    }
}
