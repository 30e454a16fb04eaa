fn main() {
    let path = std::env::args().nth(1).unwrap();
    let pts = supershape_io::read_points(std::path::Path::new(&path), supershape_io::MeshPoints::Vertices).unwrap();
    let (lo, hi) = pts.iter().fold((pts[0], pts[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    eprintln!("{} points, box {lo} {hi}", pts.len());
    let r = supershape_abstract::abstract_points(&pts, &Default::default(), &|m| eprintln!("{m}")).unwrap();
    eprintln!("{} prims coverage {}", r.primitives.len(), r.coverage);
}
