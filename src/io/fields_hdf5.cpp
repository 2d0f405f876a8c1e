#include "io/fields_hdf5.hpp"

#include "io/atomic_file.hpp"

#include <hdf5.h>

#include <cstdio>
#include <stdexcept>
#include <vector>

namespace chuteflow::io {

namespace {
void check(herr_t status, const std::string& path, const std::string& what) {
    if (status < 0) throw std::runtime_error(path + ": HDF5 error writing " + what);
}

void dataset(hid_t file, const std::string& path, const std::string& name,
             const std::vector<double>& data, int rank, const hsize_t* dims) {
    const hid_t space = H5Screate_simple(rank, dims, nullptr);
    const hid_t set = H5Dcreate2(file, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT);
    const herr_t status =
        set < 0 ? -1 : H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    if (set >= 0) H5Dclose(set);
    H5Sclose(space);
    check(status, path, name);
}

void attribute(hid_t file, const std::string& path, const char* name, double value) {
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(file, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
    const herr_t status = attr < 0 ? -1 : H5Awrite(attr, H5T_NATIVE_DOUBLE, &value);
    if (attr >= 0) H5Aclose(attr);
    H5Sclose(space);
    check(status, path, name);
}
} // namespace

void write_fields_hdf5(const std::string& path, const analysis::FieldMaps& m) {
    const std::string tmp = fresh_temporary_file(path);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors are reported by exceptions
    const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": cannot be written");
    }
    try {
        const hsize_t grid[2] = {m.nz, m.ny};
        dataset(file, path, "nu", m.bins.nu, 2, grid);
        dataset(file, path, "vx", m.bins.vx, 2, grid);
        dataset(file, path, "vy", m.bins.vy, 2, grid);
        dataset(file, path, "vz", m.bins.vz, 2, grid);
        dataset(file, path, "T", m.bins.T, 2, grid);
        if (m.bins.has_stress()) {
            for (std::size_t k = 0; k < analysis::kStressComponents; ++k)
                dataset(file, path, std::string("s_") + analysis::kStressNames[k], m.bins.stress[k],
                        2, grid);
            for (std::size_t k = 0; k < analysis::kKineticComponents; ++k)
                dataset(file, path, std::string("s_kin_") + analysis::kStressNames[k],
                        m.bins.stress_kinetic[k], 2, grid);
        }
        std::vector<double> y(m.ny), z(m.nz);
        for (std::size_t k = 0; k < m.ny; ++k) y[k] = m.y(k);
        for (std::size_t k = 0; k < m.nz; ++k) z[k] = m.z(k);
        const hsize_t ny[1] = {m.ny}, nz[1] = {m.nz};
        dataset(file, path, "y", y, 1, ny);
        dataset(file, path, "z", z, 1, nz);
        attribute(file, path, "bin_y", m.bin_y);
        attribute(file, path, "bin_z", m.bin_z);
    } catch (...) {
        H5Fclose(file);
        std::remove(tmp.c_str());
        throw;
    }
    check(H5Fflush(file, H5F_SCOPE_GLOBAL), path, "the file");
    H5Fclose(file);
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": cannot be written");
    }
}

} // namespace chuteflow::io
