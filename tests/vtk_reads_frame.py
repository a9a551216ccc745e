# An independent reader for the binary frames: VTK's own vtkXMLPolyDataReader (python3-vtk9)
# reads FRAME.vtp, and every value it finds equals the CSV frame's. Exit 0 when they agree.
#   python3 tests/vtk_reads_frame.py FRAME.vtp FRAME.csv
import sys, csv
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
vtp, csvf = sys.argv[1], sys.argv[2]
r = vtkXMLPolyDataReader(); r.SetFileName(vtp); r.Update()
pd = r.GetOutput()
n = pd.GetNumberOfPoints()
c = list(csv.DictReader(open(csvf)))
pts = pd.GetPoints(); a = pd.GetPointData()
rad, vel, om, ids = a.GetArray('radius'), a.GetArray('velocity'), a.GetArray('omega'), a.GetArray('id')
ok = n == len(c) and all(
    pts.GetPoint(k)[0] == float(c[k]['x']) and pts.GetPoint(k)[1] == float(c[k]['y']) and pts.GetPoint(k)[2] == 0 and
    rad.GetValue(k) == float(c[k]['radius']) and vel.GetTuple3(k)[0] == float(c[k]['vx']) and
    vel.GetTuple3(k)[1] == float(c[k]['vy']) and om.GetValue(k) == float(c[k]['omega']) and ids.GetValue(k) == int(c[k]['id'])
    for k in range(n))
print(n, 'grains; VTK', r.GetClassName(), 'reads it; every value equal to the CSV frame:', ok)
sys.exit(0 if ok else 1)
